// cfplan.plan(): the pipeline of `cfplan solve` (planner::planMission and the solve's
// certificate of the firmware tables), without the GIL, with the CLI's checks and names.
#include <chrono>
#include <iomanip>
#include <sstream>

#include "core/feasibility.hpp"
#include "planner/firmware_tables.hpp"
#include "planner/legs.hpp"
#include "planner/pipeline.hpp"
#include "python/src/bindings.hpp"

namespace cfplan::python {
namespace {

struct ExportedCheck {
  std::string format;
  bool feasible = false;
};

struct PlanHandle {
  planner::Plan plan;
  Mission mission;
  std::uint64_t seed = 1;
  std::vector<ExportedCheck> exported_checks;
};

struct CertificateView {
  planner::Certificate certificate;
};

std::string statusOf(const FeasibilityReport& r) {
  switch (r.overall()) {
    case Verdict::kSatisfied: return "feasible";
    case Verdict::kViolated: return "infeasible";
    case Verdict::kIndeterminate: return "indeterminate";
  }
  return "?";
}

// What solve certifies after planning: every firmware table the mission writes, decoded as
// the firmware decodes it (same message and exit code as solve).
std::vector<ExportedCheck> certifyTables(const planner::Plan& plan, const Mission& mission) {
  std::vector<ExportedCheck> out;
  for (OutputFormat f : mission.output.formats) {
    if (f != OutputFormat::kPoly4d && f != OutputFormat::kCompressed) continue;
    const FeasibilityReport r =
        checkFeasibility(planner::asFlown(plan.trajectoryFor(f), f, mission), mission.vehicle, mission.limits, mission.flightVolume());
    out.push_back({formatName(f), r.feasible()});
    if (!r.feasible()) {
      throw PlanningError(mission.file + ": the " + formatName(f) + " table is not certified after the format's rounding (" +
                          r.failedNames() + "); raise solver.trajectory.limit_margin");
    }
  }
  return out;
}

PlanHandle plan(const MissionHandle& m, std::optional<std::uint64_t> seed, const py::object& progress) {
  planner::PlanOptions options;
  options.seed = seed;
  // The callback runs with the GIL re-acquired; an exception it raises is kept and raised
  // when planning ends (the planner cannot be stopped half way).
  std::optional<py::error_already_set> callback_error;
  if (!progress.is_none()) {
    options.progress = [&progress, &callback_error](const std::string& status) {
      py::gil_scoped_acquire acquire;
      if (callback_error) return;
      try {
        progress(status);
      } catch (py::error_already_set& e) {
        callback_error = std::move(e);
      }
    };
  }
  PlanHandle h;
  h.mission = m.mission;
  h.seed = seed.value_or(m.mission.solver.seed);
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    h.plan = planner::planMission(h.mission, options);
    h.exported_checks = certifyTables(h.plan, h.mission);
    h.plan.times.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  if (callback_error) throw std::move(*callback_error);
  return h;
}

py::dict checkDict(const LimitCheck& c) {
  py::dict d;
  d["name"] = c.name;
  d["kind"] = limitKind(c.name);
  d["peak"] = c.peak;
  d["limit"] = c.limit;
  d["time_s"] = c.time_s;
  d["ok"] = c.ok();
  d["verdict"] = verdictName(c.verdict);
  d["attained"] = c.attained;
  d["segment"] = c.segment;
  d["unit"] = c.unit;
  return d;
}

std::string checkRepr(const LimitCheck& c) {
  std::ostringstream s;
  s << std::setprecision(5) << "<cfplan.Check " << c.name << " " << verdictName(c.verdict) << ": peak " << c.peak
    << (c.lowerBound() ? " >= " : " <= ") << c.limit << " " << c.unit << " (attained " << c.attained << " at t = " << c.time_s << " s)>";
  return s.str();
}

const LimitCheck& findCheck(const std::vector<LimitCheck>& checks, const std::string& name) {
  for (const LimitCheck& c : checks) {
    if (c.name == name) return c;
  }
  throw py::key_error(name);
}

}  // namespace

void bindChecks(py::module_& m) {
  py::class_<LimitCheck>(m, "Check",
                         "One certified limit over the whole trajectory, under the names of the CLI's JSON: name, verdict\n"
                         "('satisfied', 'violated', 'indeterminate'), kind, peak (certified bound), attained (largest value\n"
                         "found, at time_s), limit, segment, unit.")
      .def_readonly("name", &LimitCheck::name)
      .def_property_readonly("kind", [](const LimitCheck& c) { return std::string(limitKind(c.name)); },
                             "physical (the vehicle's), planning (the limits the user chose) or mission (workspace, clearance, ...)")
      .def_property_readonly("verdict", [](const LimitCheck& c) { return std::string(verdictName(c.verdict)); })
      .def_readonly("peak", &LimitCheck::peak, "certified bound: >= every value on the curve (<= for lower bounds)")
      .def_readonly("attained", &LimitCheck::attained, "largest value found on the curve, at time_s")
      .def_readonly("limit", &LimitCheck::limit)
      .def_readonly("time_s", &LimitCheck::time_s)
      .def_readonly("segment", &LimitCheck::segment)
      .def_readonly("unit", &LimitCheck::unit)
      .def_property_readonly("ok", &LimitCheck::ok)
      .def_property_readonly("margin", &LimitCheck::margin, "room to spare: positive when the limit is met")
      .def_property_readonly("lower_bound", &LimitCheck::lowerBound, "True for quantities that must stay above their limit")
      .def("to_dict", &checkDict, "The check as the CLI's JSON writes it.")
      .def("__repr__", &checkRepr);
}

void bindPlan(py::module_& m) {
  bindChecks(m);
  py::class_<CertificateView>(m, "Certificate", "The certificate of a plan: every limit over the whole curve, and the clearance.")
      .def_property_readonly("checks", [](const CertificateView& c) { return c.certificate.report.checks; })
      .def_property_readonly("feasible", [](const CertificateView& c) { return c.certificate.report.feasible(); })
      .def_property_readonly("status", [](const CertificateView& c) { return statusOf(c.certificate.report); })
      .def_property_readonly("min_clearance_m", [](const CertificateView& c) { return c.certificate.min_clearance_m; },
                             "vehicle surface to the nearest obstacle; None without obstacles")
      .def_property_readonly("min_clearance_time_s", [](const CertificateView& c) -> py::object {
        if (!c.certificate.min_clearance_m) return py::none();
        return py::float_(c.certificate.min_clearance_time_s);
      })
      .def_property_readonly("min_clearance_obstacle", [](const CertificateView& c) -> py::object {
        if (!c.certificate.min_clearance_m) return py::none();
        return py::str(c.certificate.min_clearance_obstacle);
      })
      .def("__getitem__", [](const CertificateView& c, const std::string& name) { return findCheck(c.certificate.report.checks, name); },
           py::arg("name"), "The check of this name ('velocity', 'tilt', ...).")
      .def("__iter__", [](const CertificateView& c) { return py::iter(py::cast(c.certificate.report.checks)); })
      .def("__len__", [](const CertificateView& c) { return c.certificate.report.checks.size(); })
      .def("__repr__", [](const CertificateView& c) {
        std::ostringstream s;
        s << "<cfplan.Certificate " << statusOf(c.certificate.report) << ", " << c.certificate.report.checks.size() << " checks";
        if (c.certificate.min_clearance_m) s << ", clearance " << std::setprecision(4) << *c.certificate.min_clearance_m << " m";
        s << ">";
        return s.str();
      });

  py::class_<PlanHandle>(m, "Plan", "What cfplan.plan() returns: the trajectory, the flight order and the certificate.")
      .def_property_readonly("trajectory", [](const PlanHandle& p) {
        return handleFor(p.plan.trajectory(), metadataFor(p.mission, p.seed), p.mission.output.memory_bytes, p.mission.file);
      }, "the certified trajectory (double precision)")
      .def_property_readonly("order", [](const PlanHandle& p) {
        std::vector<std::string> ids;
        for (std::size_t node : p.plan.ordering.order) ids.push_back(planner::nodeId(p.mission, node));
        return ids;
      }, "waypoint and leg ids in flight order")
      .def_property_readonly("legs", [](const PlanHandle& p) {
        py::list out;
        for (const planner::PlannedLeg& l : p.plan.legs) {
          const Leg& leg = p.mission.legs[l.leg];
          py::dict d;
          d["id"] = leg.id;
          d["kind"] = legKindName(leg.shape);
          d["reversed"] = l.reversed;
          d["start_time_s"] = l.start_time_s;
          d["duration_s"] = l.trajectory.duration_s();
          d["pieces"] = l.trajectory.size();
          d["parts"] = l.parts;
          d["time_scale"] = l.time_scale;
          d["deviation_bound_m"] = l.deviation_bound_m;
          d["yaw_deviation_bound_rad"] = l.yaw_deviation_bound_rad;
          out.append(d);
        }
        return out;
      }, "the mission's legs as flown (as `solve --json`'s legs), in mission order")
      .def_property_readonly("certificate", [](const PlanHandle& p) { return CertificateView{p.plan.certificate}; })
      .def_property_readonly("feasible", [](const PlanHandle& p) { return p.plan.certificate.report.feasible(); })
      .def_property_readonly("warnings", [](const PlanHandle& p) { return p.plan.warnings; })
      .def_property_readonly("times", [](const PlanHandle& p) {
        py::dict d;
        d["routes"] = p.plan.times.routes_s;
        d["order"] = p.plan.times.order_s;
        d["trajectory"] = p.plan.times.trajectory_s;
        d["verify"] = p.plan.times.verify_s;
        d["total"] = p.plan.times.total_s;
        return d;
      }, "seconds per stage, as `solve --json`'s timings_s (no export: nothing is written)")
      .def_property_readonly("length_m", [](const PlanHandle& p) { return p.plan.ordering.length_m; }, "route length start -> order -> finish")
      .def_property_readonly("route", [](const PlanHandle& p) {
        const std::vector<Eigen::Vector3d> r = p.plan.routeW();
        Array a({static_cast<py::ssize_t>(r.size()), py::ssize_t{3}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.size(); ++i) {
          for (py::ssize_t k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = r[i][k];
        }
        return a;
      }, "(K, 3) the knots' polyline: the route flown through")
      .def_property_readonly("knots", [](const PlanHandle& p) { return p.plan.optimised.knots.knots.size(); })
      .def_property_readonly("handover_stops", [](const PlanHandle& p) { return p.plan.optimised.knots.handover_stops; })
      .def_property_readonly("repair_rounds", [](const PlanHandle& p) { return p.plan.optimised.repair_rounds; })
      .def_property_readonly("optimiser", [](const PlanHandle& p) { return p.plan.optimised.optimiser; })
      .def_property_readonly("time_scale", [](const PlanHandle& p) { return p.plan.optimised.time_scale; })
      .def_property_readonly("seed", [](const PlanHandle& p) { return p.seed; })
      .def_property_readonly("exported_checks", [](const PlanHandle& p) {
        py::list l;
        for (const ExportedCheck& c : p.exported_checks) {
          py::dict d;
          d["format"] = c.format;
          d["feasible"] = c.feasible;
          l.append(d);
        }
        return l;
      }, "the firmware tables of output.formats, certified as the firmware decodes them (solve's exported_checks)")
      .def("flown", [](const PlanHandle& p, const std::string& format) {
        auto f = parseOutputFormat(format);
        if (!f || (*f != OutputFormat::kPoly4d && *f != OutputFormat::kCompressed)) throw InputError("flown: expected 'poly4d' or 'compressed'");
        py::gil_scoped_release release;
        return handleFor(planner::asFlown(p.plan.trajectoryFor(*f), *f, p.mission), metadataFor(p.mission, p.seed),
                         p.mission.output.memory_bytes, p.mission.file);
      }, py::arg("format") = "poly4d", "The firmware table as the Crazyflie decodes it (float32 / millimetres), blob by blob.")
      .def("trajectory_for", [](const PlanHandle& p, const std::string& format) {
        auto f = parseOutputFormat(format);
        if (!f) throw InputError("trajectory_for: expected poly4d, compressed, csv, json or header");
        return handleFor(p.plan.trajectoryFor(*f), metadataFor(p.mission, p.seed), p.mission.output.memory_bytes, p.mission.file);
      }, py::arg("format"),
           "The flight the file of `format` holds: the compressed table may hold a faster flight of its own (no hand-over\n"
           "stops) where the poly4d tables need them; every other format holds `trajectory`.")
      .def("__repr__", [](const PlanHandle& p) {
        std::ostringstream s;
        s << std::setprecision(4) << "<cfplan.Plan '" << p.mission.name << "': " << statusOf(p.plan.certificate.report) << ", "
          << p.plan.trajectory().size() << " pieces, " << p.plan.trajectory().duration_s() << " s, route " << p.plan.ordering.length_m << " m>";
        return s.str();
      });

  m.def("plan", &plan, py::arg("mission"), py::arg("seed") = py::none(), py::arg("progress") = py::none(),
        "Plans a mission as `cfplan solve` does (order, optimise, repair, certify, and certify the firmware tables of\n"
        "output.formats), without writing anything. Releases the GIL while it works; `progress(status: str)` is called with\n"
        "status lines. Raises InputError (mission points in obstacles, ...) or PlanningError (no certified trajectory within\n"
        "the budget) with the CLI's messages.");
}

firmware::TrajectoryMetadata metadataFor(const Mission& m, std::uint64_t seed) {
  firmware::TrajectoryMetadata md;
  md.mission_name = m.name;
  md.vehicle_preset = m.vehicle.preset;
  md.vehicle = m.vehicle;
  md.limits = m.limits;
  md.seed = seed;
  return md;
}

}  // namespace cfplan::python
