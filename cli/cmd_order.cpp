// `cfplan order MISSION`: order the waypoints only (the priority TSP), with obstacle-aware
// route lengths when the mission has obstacles, and print the order, the route length and
// the length per priority class.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include "cli/app.hpp"
#include "cli/json_util.hpp"
#include "cli/mission_reader.hpp"
#include "planner/allocate.hpp"
#include "planner/legs.hpp"
#include "planner/order.hpp"
#include "planner/world.hpp"
#include "core/error.hpp"
#include "solvers/tsp.hpp"
#include "solvers/tsp_mission.hpp"

namespace cfplan::cli {
namespace {

struct OrderOptions {
  std::string mission;
  std::optional<std::uint64_t> seed;       ///< overrides solver.seed
  std::optional<double> time_limit_s;      ///< overrides solver.tsp.time_limit
};

std::string metres(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

std::string seconds(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << v;
  return s.str();
}

// A fleet mission: the waypoints split among the drones (min-max, planner/allocate.hpp).
// Pads closer than the separation are allocated anyway (validate warns, solve refuses).
int runFleetOrder(const Mission& mission, const OrderOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  const FleetSpec& fleet = *mission.fleet;
  const std::uint64_t seed = o.seed.value_or(mission.solver.seed);
  const planner::MissionWorld world = planner::prepareFleetWorld(mission, seed);
  planner::AllocateOptions ao;
  ao.seed = o.seed;
  ao.time_limit_s = o.time_limit_s;
  const bool progress = progressAllowed(g);
  if (progress) err << "allocating " << mission.waypoints.size() << " waypoints to " << fleet.drones.size() << " drones ..." << std::flush;
  const planner::Allocation a = planner::allocateWaypoints(mission, world, ao);
  if (progress) err << "\r\033[K" << std::flush;
  if (!g.json && !g.quiet) {
    for (const auto& w : world.warnings) err << warningText(w);
    for (const auto& w : a.warnings) err << warningText(w);
    for (const PadConflict& c : padConflicts(fleet)) {
      err << "cfplan: warning: " << o.mission << ": fleet: " << c.describe(fleet) << " (allocated anyway; solve refuses this fleet)\n";
    }
  }
  const bool makespan = a.objective == FleetObjective::kMakespan;
  const double objective = makespan ? a.makespan_s : a.longest_route_m;
  if (g.json) {
    Json drones = Json::array();
    for (const auto& d : a.drones) {
      Json ids = Json::array();
      for (std::size_t i : d.order) ids.push_back(mission.waypoints[i].id);
      drones.push_back({{"id", d.id}, {"order", ids}, {"length_m", d.length_m}, {"flight_time_s", d.flight_time_s}});
    }
    Json doc = {{"drones", drones}, {"makespan_s", a.makespan_s}, {"longest_route_m", a.longest_route_m}};
    doc["total_length_m"] = a.total_length_m;
    doc["objective"] = fleetObjectiveName(a.objective);
    doc["lower_bound"] = {{"name", a.lower_bound_name}, {"value", a.lower_bound}, {"unit", makespan ? "s" : "m"},
                          {"ratio", a.lower_bound > 0.0 ? Json(objective / a.lower_bound) : Json(nullptr)}};
    Json pads = Json::array();
    for (const PadConflict& c : padConflicts(fleet)) {
      pads.push_back({{"drones", {fleet.drones[c.first].id, fleet.drones[c.second].id}}, {"pad", c.at_finish ? "finish" : "start"},
                      {"scaled_distance", c.scaled_distance}, {"distance_m", c.distance_m}});
    }
    doc["pad_conflicts"] = pads;
    doc["seed"] = a.seed;
    doc["generations"] = a.generations;
    doc["termination"] = solvers::terminationName(a.termination);
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  if (g.quiet) return 0;
  out << o.mission << ": " << mission.waypoints.size() << " waypoints, " << a.drones.size() << " drones, objective "
      << fleetObjectiveName(a.objective) << "\n";
  for (const auto& d : a.drones) {
    std::vector<std::string> ids;
    for (std::size_t i : d.order) ids.push_back(mission.waypoints[i].id);
    if (ids.empty()) ids.push_back("(no waypoints)");
    out << listLines("  " + d.id + "  " + metres(d.length_m) + " m, " + seconds(d.flight_time_s) + " s: ", ids, g.terminal, "ids") << "\n";
  }
  out << "  makespan  " << seconds(a.makespan_s) << " s (flight time estimate: rest-to-rest trapezoid per leg at the limits, plus holds)\n";
  out << "  longest   " << metres(a.longest_route_m) << " m, total " << metres(a.total_length_m) << " m\n";
  out << "  bound     " << (makespan ? seconds(a.lower_bound) + " s" : metres(a.lower_bound) + " m") << " (" << a.lower_bound_name
      << "; no allocation is better)";
  if (a.lower_bound > 0.0) out << ", ratio " << std::fixed << std::setprecision(3) << objective / a.lower_bound;
  out << "\n  solver    seed " << a.seed << ", " << a.generations << " generations, stopped by " << solvers::terminationName(a.termination) << "\n";
  return 0;
}

int runOrder(const OrderOptions& o, const GlobalOptions& g, std::ostream& out, std::ostream& err) {
  // Legs are ordered as one point each, at the middle of their flight (planner/legs.hpp);
  // which way each is flown is settled by solve.
  const Mission given = loadMissionOrThrow(o.mission);
  const Mission mission = planner::orderingMission(given);
  if (mission.fleet) return runFleetOrder(mission, o, g, out, err);
  solvers::TspOptions options = solvers::missionOptions(mission);
  if (o.seed) options.seed = *o.seed;
  // With obstacles the distances are the lengths of collision-free routes.
  const planner::MissionWorld world = planner::prepareWorld(mission, options.seed);
  if (!g.json && !g.quiet) {
    for (const auto& w : world.warnings) err << warningText(w);
  }
  const solvers::TspProblem problem = planner::orderingProblem(mission, world);
  if (o.time_limit_s) options.time_limit_s = *o.time_limit_s;
  // A Held-Karp bound tells the user how far from optimal the order can be; it costs
  // O(N^2) per iteration, negligible next to the GA for mission sizes.
  options.lower_bound_iterations = mission.waypoints.size() <= 1000 ? 100 : 0;
  const bool as_given = mission.solver.order == OrderMode::kAsGiven;

  solvers::TspSummary s;
  if (as_given) {
    s = solvers::summarizeOrder(problem, problem.waypoints);
    if (!solvers::isFeasibleOrder(problem, s.order) && !g.quiet) {
      err << "cfplan: warning: " << o.mission << ": solver.order is as_given and the list does not visit the "
          << "priorities in ascending order; flying it as written\n";
    }
  } else {
    const bool progress = progressAllowed(g);
    if (progress) {
      options.progress = [&err](const solvers::TspProgress& p) {
        err << "\rordering: generation " << p.generation << ", best " << metres(p.best_length_m) << " m";
        if (p.lower_bound_m && *p.lower_bound_m > 0.0) {
          std::ostringstream gap;
          gap << std::fixed << std::setprecision(2) << 100.0 * (p.best_length_m - *p.lower_bound_m) / *p.lower_bound_m;
          err << ", gap to bound <= " << gap.str() << " %";
        }
        err << std::flush;
      };
    }
    s = solvers::solveTsp(problem, options);
    if (progress) err << "\r\033[K" << std::flush;  // clear the progress line
  }
  const auto id = [&](std::size_t node) { return mission.waypoints[node - 1].id; };

  if (g.json) {
    Json order = Json::array();
    for (std::size_t v : s.order) order.push_back(id(v));
    Json classes = Json::array();
    for (const auto& c : s.classes) {
      Json ids = Json::array();
      for (std::size_t v : c.order) ids.push_back(id(v));
      classes.push_back({{"priority", c.priority}, {"order", ids}, {"length_m", c.length_m}});
    }
    Json doc = {{"order", order}, {"length_m", s.length_m}, {"classes", classes}};
    doc["final_leg_m"] = s.final_leg_m;
    doc["lower_bound_m"] = s.lower_bound_m ? Json(*s.lower_bound_m) : Json(nullptr);
    doc["finish"] = finishModeName(mission.finish.mode);
    doc["mode"] = as_given ? "as_given" : "optimize";
    if (!as_given) {
      doc["seed"] = options.seed;
      doc["generations"] = s.generations;
      doc["termination"] = solvers::terminationName(s.termination);
    }
    out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  if (g.quiet) return 0;
  const std::size_t legs = given.legs.size(), points = s.order.size() - legs;
  out << o.mission << ": " << points << (points == 1 ? " waypoint" : " waypoints")
      << (legs ? " and " + std::to_string(legs) + (legs == 1 ? " leg" : " legs") : std::string()) << ", finish " << finishModeName(mission.finish.mode)
      << (as_given ? ", order as given" : "") << "\n";
  std::vector<std::string> ids;
  for (std::size_t node : s.order) ids.push_back(id(node));
  out << listLines("  order     ", ids, g.terminal, "ids");
  out << "\n  length    " << metres(s.length_m) << " m\n";
  for (const auto& c : s.classes) {
    out << "  priority " << c.priority << "  " << metres(c.length_m) << " m (" << c.order.size()
        << (c.order.size() == 1 ? " waypoint" : " waypoints") << ")\n";
  }
  if (mission.finish.mode != FinishMode::kLast) out << "  final leg " << metres(s.final_leg_m) << " m\n";
  if (s.lower_bound_m) out << "  bound     " << metres(*s.lower_bound_m) << " m (no order is shorter)\n";
  if (!as_given && s.termination == solvers::TspTermination::kTrivial) {
    out << "  solver    at most two waypoints: solved exactly\n";
  } else if (!as_given) {
    out << "  solver    seed " << options.seed << ", " << s.generations << " generations, stopped by "
        << solvers::terminationName(s.termination) << "\n";
  }
  return 0;
}

}  // namespace

void setupOrder(CLI::App& app, RunState& state, std::ostream& out, std::ostream& err) {
  auto options = std::make_shared<OrderOptions>();
  CLI::App* cmd = app.add_subcommand("order", "order the waypoints only (priority TSP; route lengths around the obstacles)");
  cmd->add_option("MISSION", options->mission, "mission file (YAML, cfplan: 1)")->required();
  cmd->add_option("--seed", options->seed, "random seed of the genetic algorithm, an integer >= 0 (default: solver.seed)")
      ->check(CLI::Validator(checkNonNegativeInteger, "UINT"));
  cmd->add_option("--time-limit", options->time_limit_s,
                  "seconds for the genetic algorithm (default: solver.tsp.time_limit); a run cut by the "
                  "clock may differ between runs")
      ->check(CLI::Validator(checkPositiveNumber, "SECONDS"));
  cmd->callback([options, &state, &out, &err] { state.exit_code = runOrder(*options, state.global, out, err); });
}

}  // namespace cfplan::cli
