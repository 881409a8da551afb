#include "cli_options.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "channel.h"
#include "output_format.h"
#include "rpc_error.h"
#include "vector_parse.h"

namespace geodesic::cli {

std::chrono::system_clock::time_point ConnectionOptions::Deadline() const {
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(deadline_s));
}

void AddConnectionOptions(CLI::App* app, ConnectionOptions* options, Formats formats,
                          bool with_repeat) {
  app->add_option("--server", options->server,
                  "Server target: host:port; a comma-separated list host:port,host:port,... "
                  "(one channel, requests spread round-robin); or a gRPC URI such as "
                  "dns:///name:port (every address the name resolves to, round-robin)")
      ->capture_default_str();
  app->add_option("--deadline", options->deadline_s,
                  "Deadline of each call, seconds, > 0. Connecting gets the same budget: an "
                  "unreachable server is reported when it passes (exit code 4)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--tls-ca", options->tls_ca,
                  "Connect with TLS, trusting the server certificate's CA in this PEM file "
                  "(default: plaintext)")
      ->envname("GEODESIC_TLS_CA")
      ->check(CLI::ExistingFile);
  app->add_option("--tls-cert", options->tls_cert,
                  "Client certificate, PEM, for a server that requires one (mutual TLS; with "
                  "--tls-key and --tls-ca)")
      ->envname("GEODESIC_TLS_CLIENT_CERT")
      ->check(CLI::ExistingFile);
  app->add_option("--tls-key", options->tls_key, "Private key of --tls-cert, PEM")
      ->envname("GEODESIC_TLS_CLIENT_KEY")
      ->check(CLI::ExistingFile);
  app->add_option("--tls-server-name", options->tls_server_name,
                  "Name to check the server certificate against (default: the --server host)");
  app->add_option("--token", options->token,
                  "Bearer token for a server started with --auth-token-file (sent as "
                  "\"authorization: Bearer <token>\"); prefer the environment variable, which "
                  "stays out of the process list")
      ->envname("GEODESIC_TOKEN");
  app->add_option("--token-file", options->token_file,
                  "Read the bearer token from this file (surrounding whitespace dropped), e.g. a "
                  "mounted secret; --token wins")
      ->envname("GEODESIC_TOKEN_FILE")
      ->check(CLI::ExistingFile);
  if (formats != Formats::kNone) {
    const bool trajectory = formats == Formats::kTrajectory;
    std::vector<std::string> names = {"table", "csv", "json"};
    if (trajectory) names.emplace_back("joint-trajectory");
    app->add_option_function<std::string>(
           "--format",
           [options](const std::string& name) {
             options->format = name == "csv"                ? OutputFormat::kCsv
                               : name == "json"             ? OutputFormat::kJson
                               : name == "joint-trajectory" ? OutputFormat::kJointTrajectory
                                                            : OutputFormat::kTable;
           },
           std::string("Output on stdout: table (for people), csv (header row, then one row per "
                       "sample / entry), json (protobuf canonical JSON, one message per line)") +
               (trajectory ? ", joint-trajectory (JSON shaped like ROS's "
                             "trajectory_msgs/JointTrajectory: joint_names, points with "
                             "positions, velocities, accelerations, time_from_start)"
                           : ""))
        ->check(CLI::IsMember(names))
        ->default_str("table");
  }
  if (with_repeat) {
    app->add_option("--repeat", options->repeat,
                    "Send the request this many times over the same channel (load spreading, "
                    "smoke tests). With N > 1 stdout gets one line per request (its peer, status "
                    "and outcome) and a per-server tally instead of the trajectory")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app->add_option("--repeat-interval", options->repeat_interval_s,
                    "With --repeat: pause this long between requests, seconds (spreads a smoke "
                    "test over time, e.g. across a rolling restart)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
  }
}

void AddModelOptions(CLI::App* app, ModelOptions* options) {
  options->app = app;
  app->add_option(
         "--example", options->example,
         "Use a paper example for every input not given explicitly: " + PaperExamplesHelp())
      ->check(CLI::IsMember({"a", "b", "c"}));
  app->add_option("--robot", options->robot,
                  "Built-in robot name: planar2r, planar3r, ur5e, ur5, panda, iiwa14 (see "
                  "`geodesic robots`); default planar2r unless --lengths, --urdf or --example is "
                  "given");
  app->add_option("--urdf", options->urdf,
                  "A robot from a URDF file (with --ee-link): the chain of joints from the base "
                  "link down to the end-effector link");
  app->add_option("--ee-link", options->ee_link, "End-effector link of the --urdf robot");
  app->add_option("--base-link", options->base_link,
                  "Base link of the --urdf robot's chain; default the URDF's root");
  app->add_option("--lengths", options->lengths,
                  "Planar chain instead of a built-in robot: link lengths, metres, "
                  "comma-separated (e.g. 1,1)");
  app->add_option("--masses", options->masses,
                  "Point mass at each link tip of the --lengths chain, kg, comma-separated; "
                  "default 1 per link");
  app->add_option("--metric", options->metric,
                  "Metric on joint space: arc-length (end-effector path length), kinetic "
                  "(kinetic energy), combined (c*arc-length + d*kinetic), pose (end-effector "
                  "position and orientation, rotation weighted by --rho); default kinetic")
      ->check(CLI::IsMember({"arc-length", "kinetic", "combined", "pose"}));
  app->add_option("--c", options->c, "Weight of the arc-length metric in --metric combined, >= 0")
      ->capture_default_str();
  app->add_option("--d", options->d, "Weight of the kinetic metric in --metric combined, >= 0")
      ->capture_default_str();
  app->add_option("--rho", options->rho,
                  "Metres per radian weighing rotation against translation in --metric pose, > 0")
      ->capture_default_str();
  app->add_option("--armature", options->armature,
                  "Rotor inertia reflected to each joint, kg m^2, comma-separated (one per "
                  "joint), added to M's diagonal (kinetic and combined metrics)");
  app->add_flag("--degrees", options->degrees,
                "Angles (configurations, limits) in degrees and rates in deg/s instead of "
                "radians and rad/s. Output is always in radians");
}

bool VectorFlag(const ModelOptions& options, const std::string& flag, const std::string& text,
                const std::vector<double>* fallback, std::vector<double>* out, std::string* error) {
  if (options.Given(flag)) {
    std::optional<std::vector<double>> v = ParseVector(text, flag, options.degrees, error);
    if (!v) return false;
    *out = std::move(*v);
    return true;
  }
  if (fallback != nullptr) {
    *out = *fallback;
    return true;
  }
  *error = flag + " is required (or use --example a|b|c)";
  return false;
}

namespace {

bool ReadFile(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "--urdf: cannot read " + path;
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *text = buffer.str();
  return true;
}

}  // namespace

bool BuildRobotAndMetric(const ModelOptions& options, geodesic::v1::Robot* robot,
                         geodesic::v1::Metric* metric, std::string* error) {
  const PaperExample* example = options.Example();
  const int sources = static_cast<int>(options.Given("--robot")) +
                      static_cast<int>(options.Given("--lengths")) +
                      static_cast<int>(options.Given("--urdf"));
  if (sources > 1) {
    *error =
        "--robot, --lengths and --urdf are exclusive: give a built-in name, a planar chain "
        "or a URDF file";
    return false;
  }
  if (options.Given("--masses") && !options.Given("--lengths")) {
    *error = "--masses needs --lengths (a planar chain)";
    return false;
  }
  if ((options.Given("--ee-link") || options.Given("--base-link")) && !options.Given("--urdf")) {
    *error = "--ee-link and --base-link belong to --urdf";
    return false;
  }
  if (options.Given("--urdf")) {
    if (!options.Given("--ee-link")) {
      *error = "--urdf needs --ee-link (the end-effector link)";
      return false;
    }
    geodesic::v1::UrdfModel* urdf = robot->mutable_urdf();
    if (!ReadFile(options.urdf, urdf->mutable_urdf_xml(), error)) return false;
    urdf->set_end_effector_link(options.ee_link);
    urdf->set_base_link(options.base_link);
  } else if (options.Given("--lengths")) {
    std::optional<std::vector<double>> lengths =
        ParseVector(options.lengths, "--lengths", false, error);
    if (!lengths) return false;
    std::vector<double> masses(lengths->size(), 1.0);
    if (options.Given("--masses")) {
      std::optional<std::vector<double>> m = ParseVector(options.masses, "--masses", false, error);
      if (!m) return false;
      masses = std::move(*m);
    }
    geodesic::v1::PlanarChain* chain = robot->mutable_planar();
    for (double l : *lengths) chain->add_link_lengths(l);
    for (double m : masses) chain->add_tip_masses(m);
  } else {
    robot->set_builtin_name(options.Given("--robot") ? options.robot
                            : example != nullptr     ? example->robot
                                                     : std::string("planar2r"));
  }

  const std::string kind = options.Given("--metric") ? options.metric
                           : example != nullptr      ? example->metric
                                                     : std::string("kinetic");
  if (kind == "arc-length") {
    metric->set_kind(geodesic::v1::METRIC_KIND_ARC_LENGTH);
  } else if (kind == "kinetic") {
    metric->set_kind(geodesic::v1::METRIC_KIND_KINETIC);
  } else if (kind == "pose") {
    metric->set_kind(geodesic::v1::METRIC_KIND_POSE);
    metric->set_rho(options.rho);
  } else {
    metric->set_kind(geodesic::v1::METRIC_KIND_COMBINED);
    metric->set_c(options.Given("--c") ? options.c : example != nullptr ? example->c : 1.0);
    metric->set_d(options.Given("--d") ? options.d : example != nullptr ? example->d : 1.0);
  }
  if (kind != "combined" && (options.Given("--c") || options.Given("--d"))) {
    *error = "--c and --d weight --metric combined; the " + kind + " metric has no weights";
    return false;
  }
  if (kind != "pose" && options.Given("--rho")) {
    *error = "--rho weighs rotation in --metric pose";
    return false;
  }
  if (options.Given("--armature")) {
    std::optional<std::vector<double>> armature =
        ParseVector(options.armature, "--armature", false, error);
    if (!armature) return false;
    for (double a : *armature) metric->add_armature(a);
  }
  return true;
}

std::shared_ptr<grpc::Channel> Connect(const ConnectionOptions& options, int* exit_code) {
  std::string error;
  const std::optional<std::string> target = ResolveTarget(options.server, &error);
  if (!target) {
    std::cerr << "error: " << error << '\n';
    *exit_code = kExitUsage;
    return nullptr;
  }
  ChannelSecurity security;
  security.ca_file = options.tls_ca;
  security.cert_file = options.tls_cert;
  security.key_file = options.tls_key;
  security.server_name = options.tls_server_name;
  std::shared_ptr<grpc::Channel> channel = MakeChannel(*target, security, &error);
  if (channel == nullptr) {
    std::cerr << "error: " << error << '\n';
    *exit_code = kExitUsage;
    return nullptr;
  }
  if (!WaitForServer(*channel, options.Deadline())) {
    std::cerr << "error: server " << options.server << " unreachable: not connected within "
              << FormatNumber(options.deadline_s, 6) << " s (--deadline); channel state "
              << ConnectivityStateName(channel->GetState(false))
              << ". Is geodesic_server running and listening there?\n";
    *exit_code = kExitUnreachable;
    return nullptr;
  }
  return channel;
}

void PrepareContext(const ConnectionOptions& options, grpc::ClientContext* context) {
  context->set_deadline(options.Deadline());
  std::string token = options.token;
  if (token.empty() && !options.token_file.empty()) {
    std::ifstream in(options.token_file);
    std::getline(in, token, '\0');
    const size_t first = token.find_first_not_of(" \t\r\n");
    const size_t last = token.find_last_not_of(" \t\r\n");
    token = first == std::string::npos ? "" : token.substr(first, last - first + 1);
  }
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
}

std::string DescribeQuery(const geodesic::v1::Robot& robot, const geodesic::v1::Metric& metric) {
  std::string out;
  if (robot.has_planar()) {
    std::vector<double> lengths(robot.planar().link_lengths().begin(),
                                robot.planar().link_lengths().end());
    out = "planar chain, lengths " + FormatVector(lengths, 6);
  } else if (robot.has_urdf()) {
    out = "URDF robot, end effector " + robot.urdf().end_effector_link();
  } else {
    out = robot.builtin_name();
  }
  switch (metric.kind()) {
    case geodesic::v1::METRIC_KIND_ARC_LENGTH:
      out += ", arc-length metric";
      break;
    case geodesic::v1::METRIC_KIND_KINETIC:
      out += ", kinetic-energy metric";
      break;
    case geodesic::v1::METRIC_KIND_COMBINED:
      out += ", combined metric c = " + FormatNumber(metric.c(), 6) +
             ", d = " + FormatNumber(metric.d(), 6);
      break;
    case geodesic::v1::METRIC_KIND_POSE:
      out += ", pose metric rho = " + FormatNumber(metric.rho(), 6) + " m/rad";
      break;
    default:
      break;
  }
  return out;
}

}  // namespace geodesic::cli
