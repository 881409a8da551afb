#pragma once
// The Riemannian-surface figure (paper Fig. 5) from a server: the metric comes from
// EvaluateMetric (g and ∂g at q = (0, θ2)), the embedding from surface_embedding.h, the drawing
// from svg_surface.h. Used by `geodesic metric --surface` and `shoot`/`solve --plot-surface`.

#include <functional>
#include <iosfwd>
#include <string>

#include <grpcpp/grpcpp.h>

#include "geodesic/v1/geodesic.grpc.pb.h"
#include "surface_embedding.h"
#include "svg_surface.h"

namespace geodesic::cli {

/// Sets the deadline (and token) on each call's context.
using ContextPreparer = std::function<void(grpc::ClientContext*)>;

/// What BuildServerSurface found besides the surface.
struct ServerSurfaceInfo {
  grpc::Status status;      ///< the failed call's status (OK when the failure was not an RPC's)
  std::string description;  ///< the metric's description from the server
  /// max over check points of |first fundamental form − g| / max|g|, against g evaluated by
  /// the server at (θ1, θ2) points that are not sampling nodes.
  double isometry_error = 0.0;
  int isometry_points = 0;
};

/// Builds the embedding of the robot's metric. False with *error when a call fails (info->status
/// set), the robot does not have 2 joints, the metric depends on θ1, θ2's range is unbounded
/// but not periodic, or the embedding fails.
bool BuildServerSurface(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                        const v1::Robot& robot, const v1::Metric& metric, SurfaceEmbedding* surface,
                        ServerSurfaceInfo* info, std::string* error);

/// Builds the surface and writes the figure to path. With `summary`, prints what was drawn
/// (and the isometry check) to out; the partial-angle notice goes to out with `summary`,
/// otherwise to err. Returns the exit code: 0, kExitUsage (robot or metric not embeddable),
/// the RPC's exit code, or kExitOutputError.
int WriteSurfaceFigure(v1::GeodesicService::Stub& stub, const ContextPreparer& prepare,
                       const v1::Robot& robot, const v1::Metric& metric,
                       const SurfaceFigure& figure, const std::string& path, bool summary,
                       std::ostream& out, std::ostream& err);

}  // namespace geodesic::cli
