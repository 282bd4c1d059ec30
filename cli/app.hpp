#pragma once
// The command-line frame shared by every subcommand. Only cli/ sees CLI11.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cli/terminal.hpp"
#include "core/error.hpp"

namespace CLI {
class App;
}

namespace cfplan::cli {

/// Flags every subcommand understands.
struct GlobalOptions {
  bool json = false;   ///< machine-readable result on stdout, nothing else on stdout
  bool quiet = false;  ///< no summary, no progress
  Terminal terminal;   ///< where stdout goes: colour and shortened lists on a terminal only
};

/// What a subcommand reports back to main: its exit code.
struct RunState {
  GlobalOptions global;
  int exit_code = 0;
};

/// True when progress may be drawn: stderr is a terminal and neither --json nor --quiet.
bool progressAllowed(const GlobalOptions& g);

/// Runs `f`; an Error from it is thrown again (same exit code) as "INPUT: OUTPUT: message",
/// so that an exporter's "piece 3: ..." names the file it came from and the one it was for.
template <class F>
auto withFileContext(const std::string& input, const std::string& output, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    std::string m = e.what();
    for (const std::string* name : {&input, &output}) {
      if (m.rfind(*name + ": ", 0) == 0) m.erase(0, name->size() + 2);
    }
    throw Error(e.code(), input + ": " + output + ": " + m);
  }
}

/// CLI11 validators with readable messages: a non-negative integer (CLI11 wrapped "-1" to
/// 2^64 - 1 for unsigned options) and a positive number (its own message printed DBL_MAX).
std::string checkNonNegativeInteger(std::string& value);
std::string checkPositiveNumber(std::string& value);
/// A file name given to a flag: not empty, not a flag (`--junit --json`).
std::string checkFileName(std::string& value);

/// Runs the whole program; returns the process exit code. Never throws. The first form
/// detects the terminal (detectTerminal()); the second is told (tests).
int runMain(int argc, char** argv, std::ostream& out, std::ostream& err);
int runMain(int argc, char** argv, std::ostream& out, std::ostream& err, const Terminal& terminal);

/// Comma-separated finite numbers ("0.12,0.3"); nothing when any item is not one.
std::optional<std::vector<double>> parseNumberList(const std::string& text);

/// Three comma-separated numbers ("X,Y,Z", metres) of a flag such as --offset; InputError
/// naming the flag otherwise.
Eigen::Vector3d parseVector3(const std::string& flag, const std::string& text);

// One setup function per subcommand (CLI11's "subcommands in files" shape): each adds its
// subcommand, binds its options and registers a callback that sets state.exit_code.
void setupValidate(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupOrder(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupExport(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupInfo(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupSolve(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupCheck(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupPlot(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupSimulate(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);
void setupFit(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err);

}  // namespace cfplan::cli
