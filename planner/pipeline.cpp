#include "planner/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "planner/knots.hpp"
#include "planner/legs.hpp"
#include "planner/order.hpp"
#include "planner/repair.hpp"
#include "planner/verify.hpp"
#include "planner/world.hpp"

namespace cfplan::planner {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One flight per format (issue 21): the knots' hand-over stops serve the poly4d tables (15
// pieces per region); compressed pieces are smaller, so a compressed table often holds the
// flight in one blob without them. And the shared flight's short pieces cost the
// compressed table a slower flight of its own (its millimetres), where planning for it
// alone keeps every piece at least half a second long. In either case plan it again for
// compressed alone, on the same order and world, and keep it when it certifies and is
// shorter.
std::optional<FormatFlight> compressedAloneFlight(const Mission& mission, const Plan& shared, const MissionWorld& world,
                                                  const ProgressFn& progress) {
  if (!mission.output.writes(OutputFormat::kCompressed) || mission.output.formats.size() < 2) return std::nullopt;
  const bool stops = shared.optimised.knots.handover_stops > 0 && (mission.output.writes(OutputFormat::kPoly4d) || mission.output.writes(OutputFormat::kHeader));
  const bool slowed = shared.compressed_flight.has_value();
  if (!stops && !slowed) return std::nullopt;
  Mission alone = mission;
  alone.output.formats = {OutputFormat::kCompressed};
  // Only when compressed holds the flight in one blob, and only for flights the whole NLP
  // plans: planning again costs a second optimisation, which is cheap for flights of at
  // most 90 pieces but would double the time of a long mission.
  KnotPlan knots = planKnots(alone, shared.ordering, world);
  if (knots.handover_stops > 0) return std::nullopt;
  if (!stops && knots.knots.size() > static_cast<std::size_t>(mission.solver.trajectory.nlp_max_knots)) return std::nullopt;
  if (progress) progress(stops ? "planning the compressed table's own flight (fewer hand-over stops)" : "planning the compressed table's own flight (longer pieces)");
  try {
    FormatFlight own;
    own.optimised = optimiseTrajectory(alone, std::move(knots), world, progress);
    own.certificate = certifyPlan(alone, own.optimised.trajectory, world);
    if (!own.certificate.report.feasible() || own.optimised.trajectory.duration_s() >= shared.trajectoryFor(OutputFormat::kCompressed).duration_s()) {
      return std::nullopt;
    }
    return own;
  } catch (const PlanningError&) {
    return std::nullopt;  // the shared flight serves compressed too
  } catch (const InputError&) {
    return std::nullopt;  // (the format could not hold it: the shared flight's table was certified)
  }
}

// The shared flight slowed for the compressed table alone (its rounding needed more than the
// other formats'), certified as the flight it is; nothing when it does not certify (the
// export then refuses the compressed table and says why).
std::optional<FormatFlight> slowedForCompressed(const Mission& mission, const OptimisedTrajectory& shared, const MissionWorld& world) {
  FormatFlight own;
  own.optimised = shared;
  own.optimised.compressed.reset();
  own.optimised.trajectory = shared.compressed->trajectory;
  own.optimised.time_scale = shared.compressed->time_scale;
  own.optimised.optimiser = shared.compressed->optimiser;
  own.certificate = certifyPlan(mission, own.optimised.trajectory, world);
  if (!own.certificate.report.feasible()) return std::nullopt;
  return own;
}

}  // namespace

std::vector<Eigen::Vector3d> Plan::routeW() const {
  std::vector<Eigen::Vector3d> route;
  for (const solvers::Knot& k : optimised.knots.knots) route.push_back(k.position_W);
  return route;
}

Plan planMission(const Mission& mission, const PlanOptions& options) {
  if (!mission.legs.empty()) return planMissionWithLegs(mission, options);
  const auto t_total = Clock::now();
  Plan plan;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };

  auto t0 = Clock::now();
  say("building the collision world and routes");
  const MissionWorld world = prepareWorld(mission, options.seed.value_or(mission.solver.seed));
  plan.warnings = world.warnings;
  plan.times.routes_s = since(t0);

  say("ordering waypoints");
  plan.ordering = orderWaypoints(mission, world, options.seed);
  plan.warnings.insert(plan.warnings.end(), plan.ordering.warnings.begin(), plan.ordering.warnings.end());
  plan.times.order_s = since(t0);
  refuseImpossibleFlight(mission, plan.ordering);

  t0 = Clock::now();
  const TableFlights tables = options.one_flight_for_all_formats ? TableFlights::kShared : TableFlights::kCompressedOfItsOwn;
  plan.optimised = optimiseTrajectory(mission, planKnots(mission, plan.ordering, world), world, options.progress, tables);
  plan.warnings.insert(plan.warnings.end(), plan.optimised.warnings.begin(), plan.optimised.warnings.end());
  plan.times.trajectory_s = since(t0);

  t0 = Clock::now();
  say("verifying");
  plan.certificate = certifyPlan(mission, plan.optimised.trajectory, world);
  plan.times.verify_s = since(t0);
  if (!plan.certificate.report.feasible()) {
    plan.times.total_s = since(t_total);
    throw PlanningError(mission.file + ": no certified feasible" + std::string(world.world ? ", collision-free" : "") +
                        " trajectory was found within the budget: " + failedChecks(plan.certificate.report) +
                        ". Raise the limits (e.g. limits.velocity, limits.motor_thrust_fraction), move the waypoints or obstacles");
  }
  t0 = Clock::now();
  if (plan.optimised.compressed) plan.compressed_flight = slowedForCompressed(mission, plan.optimised, world);
  if (!options.one_flight_for_all_formats) {
    if (auto own = compressedAloneFlight(mission, plan, world, options.progress)) plan.compressed_flight = std::move(own);
  }
  plan.times.trajectory_s += since(t0);
  plan.times.total_s = since(t_total);
  return plan;
}

Plan slowedPlan(const Plan& plan, const Mission& mission, double scale) {
  if (!(scale > 1.0) || !std::isfinite(scale)) throw LogicError("slowedPlan: the scale must be above 1");
  Plan slow = plan;
  slow.optimised.trajectory = plan.trajectory().stretched(scale);
  slow.optimised.time_scale *= scale;
  for (PlannedLeg& leg : slow.legs) {
    leg.start_time_s *= scale;
    leg.time_scale *= scale;
    leg.trajectory = leg.trajectory.stretched(scale);
  }
  MissionWorld world;
  if (!mission.obstacles.empty()) world.world = geometry::CollisionWorld::fromMission(mission);
  slow.certificate = certifyPlan(mission, slow.optimised.trajectory, world);
  if (!slow.certificate.report.feasible()) {
    throw PlanningError(mission.file + ": the flight " + std::to_string(scale) + " times slower is not certified: " + failedChecks(slow.certificate.report));
  }
  if (slow.compressed_flight) {
    // The compressed table's own flight, slowed alike (its rounding may still need it).
    OptimisedTrajectory& c = slow.compressed_flight->optimised;
    c.trajectory = c.trajectory.stretched(scale);
    c.time_scale *= scale;
    slow.compressed_flight->certificate = certifyPlan(mission, c.trajectory, world);
    if (!slow.compressed_flight->certificate.report.feasible()) slow.compressed_flight.reset();
  }
  return slow;
}

}  // namespace cfplan::planner
