#include "cli/app.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <ostream>
#include <sstream>

#include <unistd.h>

#include "core/error.hpp"

namespace cfplan::cli {

bool progressAllowed(const GlobalOptions& g) { return !g.json && !g.quiet && ::isatty(STDERR_FILENO) == 1; }

int runMain(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"cfplan: plans Crazyflie trajectories from mission files: orders waypoints, optimises\n"
               "collision-free min-snap polynomials, certifies feasibility and exports firmware blobs."};
  app.set_version_flag("--version", std::string("cfplan ") + CFPLAN_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global flags are accepted after the subcommand too
  RunState state;
  app.add_flag("--json", state.global.json, "machine-readable result on stdout, nothing else on stdout");
  app.add_flag("-q,--quiet", state.global.quiet, "no summary and no progress; errors still go to stderr");

  setupValidate(app, state, out, err);
  setupOrder(app, state, out, err);
  setupExport(app, state, out, err);
  setupInfo(app, state, out, err);
  setupSolve(app, state, out, err);
  setupCheck(app, state, out, err);
  setupPlot(app, state, out, err);
  setupSimulate(app, state, out, err);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e, out, err);  // --help (of the right subcommand) and --version
  } catch (const CLI::ParseError& e) {
    // Usage errors: the message, then a pointer to --help; exit code 2 as for any bad input.
    err << "cfplan: " << e.what() << "\n";
    err << "Run 'cfplan --help' (or 'cfplan COMMAND --help') for usage.\n";
    return static_cast<int>(ExitCode::kInvalidInput);
  } catch (const Error& e) {
    err << "cfplan: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    err << "cfplan: internal error: " << e.what() << "\n";
    return 70;  // EX_SOFTWARE: a bug in cfplan, never a verdict about the input
  }
  return state.exit_code;
}

Eigen::Vector3d parseVector3(const std::string& flag, const std::string& text) {
  Eigen::Vector3d v;
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (n >= 3 || used == 0 || used != item.size() || !std::isfinite(x)) {
      throw InputError(flag + " " + text + ": expected three numbers X,Y,Z in metres, e.g. " + flag + " 0,0,1");
    }
    v[n++] = x;
  }
  if (n != 3) throw InputError(flag + " " + text + ": expected three numbers X,Y,Z in metres, e.g. " + flag + " 0,0,1");
  return v;
}


}  // namespace cfplan::cli
