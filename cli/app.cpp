#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <ostream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"

namespace cfplan::cli {

std::string checkNonNegativeInteger(std::string& value) {
  const bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
  return digits ? std::string() : "expected an integer >= 0, got '" + value + "'";
}

std::string checkPositiveNumber(std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  const bool ok = !value.empty() && end == value.c_str() + value.size() && std::isfinite(v) && v > 0;
  return ok ? std::string() : "expected a positive number, got '" + value + "'";
}

std::string checkFileName(std::string& value) {
  if (value.empty()) return "expected a file name, got an empty string";
  // `--junit --json` took "--json" as the file: a value that looks like a flag is a mistake.
  if (value[0] == '-') return "expected a file name, got '" + value + "' (a flag?); a file whose name starts with '-' is ./" + value;
  return std::string();
}

bool progressAllowed(const GlobalOptions& g) { return !g.json && !g.quiet && ::isatty(STDERR_FILENO) == 1; }

namespace {

// What --help shows after each option instead of CLI11's type names (TEXT, FLOAT,
// UINT:UINT): the thing to type, with its unit where it has one. Looked up by the command
// and the option's first long name (or the positional's name), then by the name alone.
const char* placeholderFor(const std::string& command, const std::string& name) {
  static const std::map<std::string, const char*> by_command = {
      {"plot.--output", "FILE.html|FILE.svg"},
      {"export.--output", "FILE"},
      {"solve.--output", "DIR"},
      {"export.--timescale", "S"},
      {"order.--seed", "N"},
      {"solve.--seed", "N"},
      {"simulate.--seed", "N"},
  };
  static const std::map<std::string, const char*> by_name = {
      {"MISSION", "FILE"},
      {"TRAJ", "FILE"},
      {"--mission", "FILE"},
      {"--junit", "FILE"},
      {"--report", "FILE.html|FILE.svg"},
      {"--log", "FILE.csv|DIR/"},
      {"--output", "PATH"},
      {"--seed", "N"},
      {"--jobs", "N"},
      {"--time-limit", "SECONDS"},
      {"--timescale", "S"},
      {"--formats", "FORMAT,..."},
      {"--to", "FORMAT"},
      {"--from", "FORMAT"},
      {"--vehicle", "NAME"},
      {"--heading", "firmware|seed"},
      {"--controller", "mellinger|lee"},
      {"--motor-model", "first|second"},
      {"--limit", "KEY=VALUE"},
      {"--firmware", "YEAR.MONTH"},
      {"--offset", "X,Y,Z"},
      {"--wind", "X,Y,Z"},
      {"--shard", "K/N"},
      {"--separation", "RXY,RZ"},
      {"--separation-margin", "M"},
      {"--memory-bytes", "BYTES"},
      {"--tolerance-mm", "MM"},
      {"--yaw-tolerance-deg", "DEGREES"},
      {"--symbol", "NAME"},
      {"--initial-error", "M"},
      {"--mass-scale", "K"},
      {"--thrust-scale", "K"},
      {"--controller-mass", "KG"},
      {"--position-noise", "M"},
      {"--velocity-noise", "M/S"},
      {"--latency", "SECONDS"},
      {"--motor-tau", "SECONDS"},
      {"--tolerance", "M"},
  };
  if (auto it = by_command.find(command + "." + name); it != by_command.end()) return it->second;
  if (auto it = by_name.find(name); it != by_name.end()) return it->second;
  return nullptr;
}

// Replaces every option's type name by its placeholder; validators keep checking but no
// longer append their names (":UINT", ":POSITIVE").
void applyPlaceholders(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* opt : sub->get_options()) {
      if (opt->get_type_size() == 0) continue;  // a flag
      const std::string name = opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front();
      const char* p = placeholderFor(sub->get_name(), name);
      if (p == nullptr) continue;
      opt->type_name(p);
      for (int i = 0;; ++i) {
        CLI::Validator* v = nullptr;
        try {
          v = opt->get_validator(i);
        } catch (const CLI::OptionNotFound&) {
          break;
        }
        v->description("");
      }
    }
  }
}

}  // namespace

int runMain(int argc, char** argv, std::ostream& out, std::ostream& err) { return runMain(argc, argv, out, err, detectTerminal()); }

int runMain(int argc, char** argv, std::ostream& out, std::ostream& err, const Terminal& terminal) {
  CLI::App app{"cfplan: plans Crazyflie trajectories from mission files: orders waypoints, optimises\n"
               "collision-free min-snap polynomials, certifies feasibility and exports firmware blobs."};
  app.set_version_flag("--version", std::string("cfplan ") + CFPLAN_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global flags are accepted after the subcommand too
  RunState state;
  state.global.terminal = terminal;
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
  setupFit(app, state, out, err);

  applyPlaceholders(app);

  // Every subcommand's --help also names the global flags (CLI11 lists only its own).
  for (CLI::App* sub : app.get_subcommands({})) {
    sub->footer("Global flags (before or after the command): --json (machine-readable result on stdout, also for errors: "
                "{\"error\": {\"code\", \"message\"}}), -q/--quiet.");
  }

  // --json is looked for by hand: a usage error stops CLI11 before it sets the flag.
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::string(argv[i]) == "--json";
  // With --json, every failure is still one JSON document on stdout (and the message on stderr).
  auto fail = [&](int code, const std::string& message) {
    if (json) {
      out << nlohmann::ordered_json{{"error", {{"code", code}, {"message", message}}}}.dump(2, ' ', false, nlohmann::json::error_handler_t::replace)
          << "\n";
    }
    return code;
  };
  // The first word that is not a flag names the command: say so when it is not one
  // (CLI11 said only "A subcommand is required").
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    std::string names;
    bool known = false;
    for (CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == a;
    }
    if (!known) {
      const std::string message = "unknown command '" + a + "'; the commands are " + names;
      err << errorText(message) << "Run 'cfplan --help' for usage.\n";
      return fail(static_cast<int>(ExitCode::kInvalidInput), message);
    }
    break;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e, out, err);  // --help (of the right subcommand) and --version
  } catch (const CLI::ParseError& e) {
    // Usage errors: the message, then a pointer to --help; exit code 2 as for any bad input.
    err << errorText(e.what());
    err << "Run 'cfplan --help' (or 'cfplan COMMAND --help') for usage.\n";
    return fail(static_cast<int>(ExitCode::kInvalidInput), e.what());
  } catch (const Error& e) {
    err << errorText(e.what());  // one prefix: a diagnostic names its place and severity already
    return fail(static_cast<int>(e.code()), e.what());
  } catch (const std::exception& e) {
    err << "cfplan: error: internal error (a bug in cfplan): " << e.what() << "\n";
    return fail(70, std::string("internal error: ") + e.what());  // EX_SOFTWARE: a bug in cfplan, never a verdict about the input
  }
  return state.exit_code;
}

std::optional<std::vector<double>> parseNumberList(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x)) return std::nullopt;
    out.push_back(x);
  }
  if (out.empty() || (!text.empty() && text.back() == ',')) return std::nullopt;
  return out;
}

Eigen::Vector3d parseVector3(const std::string& flag, const std::string& text) {
  const auto v = parseNumberList(text);
  if (!v || v->size() != 3) throw InputError(flag + " " + text + ": expected three numbers X,Y,Z in metres, e.g. " + flag + " 0,0,1");
  return {(*v)[0], (*v)[1], (*v)[2]};
}


}  // namespace cfplan::cli
