// geodesic: command-line client of the geodesic solver service.
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "rpc_error.h"

int main(int argc, char** argv) {
  using namespace geodesic::cli;
  CLI::App app(
      "geodesic: query the geodesic solver service (geodesic_server) over gRPC.\n"
      "Angles are radians (rates rad/s) unless --degrees; lengths metres; times seconds.\n"
      "The paper's examples: --example a|b|c on shoot, solve and metric.");
  app.footer(
      "Exit codes: 0 success; 2 usage error (bad flag or value, nothing sent); 3 server error "
      "(the server answered with an error status, printed with its code, message and field "
      "violations; also NOT_SERVING for health); 4 server unreachable within --deadline; 5 the "
      "answer arrived but the solve did not converge (solve) or the integration did not reach "
      "t-final (shoot); 6 the output (e.g. --plot file) could not be written.\n"
      "Output formats (--format): table (summary and sample table), csv (header "
      "t,q.<joint>...,qd.<joint>...,qdd.<joint>...,x,y,z,speed for shoot/solve, the joints named "
      "as the robot "
      "names them; robots: one row per joint), json (protobuf canonical JSON, "
      "one response message per line: NDJSON of the streamed messages for shoot/solve).\n"
      "Run `geodesic SUBCOMMAND --help` for the flags of each subcommand.");
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand");

  CommandAction run;
  AddShootCommand(&app, &run);
  AddSolveCommand(&app, &run);
  AddBatchCommand(&app, &run);
  AddMetricCommand(&app, &run);
  AddRobotsCommand(&app, &run);
  AddHealthCommand(&app, &run);
  AddViewCommand(&app, &run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return run ? run() : kExitUsage;
}
