#include "surface_flags.h"

#include <iostream>

#include "surface_figure.h"

namespace geodesic::cli {

void AddSurfaceOption(CLI::App* app, const std::string& flag, bool with_geodesic,
                      std::string* path) {
  app->add_option(flag, *path,
                  std::string("Write the Riemannian surface (paper Fig. 5) as SVG: an isometric "
                              "embedding of a 2-joint arm's metric, which must depend on joint "
                              "2 only, as a surface of revolution with its theta1/theta2 grid") +
                      (with_geodesic ? " and the geodesic drawn on it" : " and q marked"));
}

int PlotSurface(const ConnectionOptions& connection, v1::GeodesicService::Stub& stub,
                const v1::Robot& robot, const v1::Metric& metric, const Trajectory& trajectory,
                const std::vector<double>& q, const std::string& title, const std::string& path) {
  SurfaceFigure figure;
  figure.title = title;
  for (const TrajectoryPoint& p : trajectory.points) {
    if (p.q.size() != 2) break;
    figure.curve_theta1.push_back(p.q[0]);
    figure.curve_theta2.push_back(p.q[1]);
  }
  if (q.size() == 2) {
    figure.has_point = true;
    figure.point_theta1 = q[0];
    figure.point_theta2 = q[1];
  }
  const auto prepare = [&](grpc::ClientContext* context) { PrepareContext(connection, context); };
  return WriteSurfaceFigure(stub, prepare, robot, metric, figure, path,
                            connection.format == OutputFormat::kTable, std::cout, std::cerr);
}

}  // namespace geodesic::cli
