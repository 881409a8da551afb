#pragma once
// Flags shared by the subcommands (server, deadline, output format, robot, metric) and their
// translation into request messages.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <CLI/CLI.hpp>

#include "geodesic/v1/geodesic.pb.h"
#include "paper_examples.h"

namespace geodesic::cli {

enum class OutputFormat { kTable, kCsv, kJson, kJointTrajectory };

/// Which --format values a subcommand offers: none, table/csv/json, or those plus
/// joint-trajectory (the trajectory commands).
enum class Formats { kNone, kBasic, kTrajectory };

/// --server, --deadline, --format, --repeat.
struct ConnectionOptions {
  std::string server = "127.0.0.1:50051";
  double deadline_s = 30.0;
  OutputFormat format = OutputFormat::kTable;
  int repeat = 1;
  double repeat_interval_s = 0.0;  ///< pause between repeated requests
  /// TLS: the CA that signed the server's certificate (PEM file); empty: plaintext.
  std::string tls_ca;
  /// Client certificate and key (PEM files) for a server that asks for one (mutual TLS).
  std::string tls_cert, tls_key;
  /// Name to verify the server's certificate against, when it differs from the --server host.
  std::string tls_server_name;
  /// Bearer token sent as "authorization: Bearer <token>" (--token or GEODESIC_TOKEN).
  std::string token;
  /// A file holding the token (--token-file or GEODESIC_TOKEN_FILE; a mounted secret).
  std::string token_file;

  std::chrono::system_clock::time_point Deadline() const;
};

/// Adds --server, --deadline, the TLS flags and --token (and --format, --repeat when asked) to a
/// subcommand.
void AddConnectionOptions(CLI::App* app, ConnectionOptions* options, Formats formats,
                          bool with_repeat);

/// --example, --robot | --lengths/--masses | --urdf/--ee-link/--base-link,
/// --metric/--c/--d/--rho/--armature, --degrees.
struct ModelOptions {
  std::string example;  ///< "", "a", "b", "c"
  std::string robot;    ///< built-in name
  std::string lengths, masses;
  std::string urdf, ee_link, base_link;  ///< URDF file and its chain's links
  std::string metric;                    ///< arc-length | kinetic | combined | pose
  double c = 1.0, d = 1.0, rho = 1.0;
  std::string armature;
  bool degrees = false;

  CLI::App* app = nullptr;  ///< to ask which flags were given explicitly

  bool Given(const std::string& flag) const { return app->count(flag) > 0; }
  /// The selected paper example, or nullptr.
  const PaperExample* Example() const { return FindPaperExample(example); }
};

void AddModelOptions(CLI::App* app, ModelOptions* options);

/// Fills robot and metric from the flags, the example supplying defaults that explicit flags
/// override. Returns false with *error on a bad value (usage error).
bool BuildRobotAndMetric(const ModelOptions& options, geodesic::v1::Robot* robot,
                         geodesic::v1::Metric* metric, std::string* error);

/// The vector flag `flag` (e.g. "--q0"), parsed with --degrees; when not given, `fallback`
/// (from the example) if non-null; otherwise an error naming the flag as required.
bool VectorFlag(const ModelOptions& options, const std::string& flag, const std::string& text,
                const std::vector<double>* fallback, std::vector<double>* out, std::string* error);

/// Connects and reports unreachable servers. Returns nullptr (after printing why to stderr and
/// setting *exit_code) when the target is malformed or not connected before the deadline.
std::shared_ptr<grpc::Channel> Connect(const ConnectionOptions& options, int* exit_code);

/// Sets the deadline and the token on a fresh context.
void PrepareContext(const ConnectionOptions& options, grpc::ClientContext* context);

/// "planar2r, kinetic-energy metric" style one-line description of the query.
std::string DescribeQuery(const geodesic::v1::Robot& robot, const geodesic::v1::Metric& metric);

}  // namespace geodesic::cli
