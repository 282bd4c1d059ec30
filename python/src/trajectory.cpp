// cfplan.Trajectory: the piecewise polynomial with Crazyswarm2's attributes (polynomials,
// .px.p, ...), evaluation, the CLI's files as bytes and the firmware memory plan.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/flatness.hpp"
#include "export/compressed.hpp"
#include "export/csv.hpp"
#include "export/memory_plan.hpp"
#include "export/poly4d.hpp"
#include "export/trajectory_io.hpp"
#include "python/src/bindings.hpp"

namespace cfplan::python {
namespace {

/// One axis of a piece: Crazyswarm2's `Polynomial` (coefficients `p`, ascending powers).
struct PyPolynomial {
  Polynomial poly;
};

/// One piece: Crazyswarm2's `Polynomial4D` (duration, px, py, pz, pyaw).
struct PyPiece {
  Segment segment;
};

/// What eval() returns, Crazyswarm2's TrajectoryOutput plus the higher derivatives.
struct Output {
  Eigen::Vector3d pos, vel, acc, jerk, snap, omega;
  double yaw = 0, yaw_rate = 0, yaw_acceleration = 0;
};

Array coefficients(const Polynomial& p) {
  Array a(kPolynomialCoefficients);
  auto v = a.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < kPolynomialCoefficients; ++k) v(k) = p.c[static_cast<std::size_t>(k)];
  return a;
}

// Body rates from the flatness map in the firmware's heading convention (what pptraj.c and
// its controllers fly), with the exact body yaw rate; NaN in free fall.
Output outputAt(const FlatState& s) {
  static const Vehicle kVehicle = [] {
    Vehicle v = *Vehicle::fromPreset("cf21");
    v.heading = HeadingConvention::kFirmware;
    return v;
  }();
  Output o{s.position_W, s.velocity_W, s.acceleration_W, s.jerk_W, s.snap_W, Eigen::Vector3d::Constant(std::nan("")),
           s.yaw_rad, s.yaw_rate_radps, s.yaw_acceleration_radps2};
  const FlatnessOutputs f = flatnessMap(s, kVehicle);
  if (f.defined) o.omega = f.omega_B;
  return o;
}

OutputFormat parseFormatArg(const std::string& name, bool firmware_only) {
  auto f = parseOutputFormat(name);
  if (!f || (firmware_only && *f != OutputFormat::kPoly4d && *f != OutputFormat::kCompressed)) {
    throw InputError("format '" + name + "': expected " + std::string(firmware_only ? "poly4d or compressed" : "poly4d, compressed, csv, json or header"));
  }
  return *f;
}

firmware::WriteOptions writeOptions(const TrajectoryHandle& h, std::optional<std::size_t> memory_bytes) {
  firmware::WriteOptions w;
  w.metadata = h.metadata;
  w.memory.memory_bytes = memory_bytes.value_or(h.memory_bytes);
  w.memory.source = h.source;
  return w;
}

py::bytes serialised(const TrajectoryHandle& h, OutputFormat f) {
  std::string s;
  {
    py::gil_scoped_release release;
    s = firmware::serialiseTrajectory(h.trajectory, f, writeOptions(h, std::nullopt));
  }
  return py::bytes(s);
}

TrajectoryHandle loadTrajectory(const std::string& path, const std::optional<std::string>& format) {
  std::optional<OutputFormat> forced;
  if (format) forced = parseFormatArg(*format, false);
  py::gil_scoped_release release;
  firmware::LoadedTrajectory l = firmware::readTrajectoryFile(path, forced);
  TrajectoryHandle h{std::move(l.trajectory), std::move(l.metadata), std::move(l.manifest), l.format, 4096, path};
  if (h.manifest) h.memory_bytes = h.manifest->memory_bytes;
  return h;
}

TrajectoryHandle fromPieces(const py::object& rows) {
  // (N, 33) rows as the CSV has them: duration, x0..x7, y0..y7, z0..z7, yaw0..yaw7.
  auto a = py::cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(rows);
  if (a.ndim() != 2 || a.shape(1) != firmware::kCsvColumns) {
    throw InputError("from_rows: expected an (N, 33) array [duration, x0..x7, y0..y7, z0..z7, yaw0..yaw7]");
  }
  auto v = a.unchecked<2>();
  std::vector<Segment> segments(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    Segment& s = segments[static_cast<std::size_t>(i)];
    s.duration_s = v(i, 0);
    for (std::size_t axis = 0; axis < kAxisCount; ++axis) {
      for (std::size_t k = 0; k < kPolynomialCoefficients; ++k) s.axes[axis].c[k] = v(i, static_cast<py::ssize_t>(1 + 8 * axis + k));
    }
  }
  return handleFor(Trajectory(std::move(segments)), {}, 4096, "<rows>");
}

py::dict sample(const TrajectoryHandle& h, const py::object& times) {
  auto ts = py::cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(times);
  if (ts.ndim() != 1) throw InputError("sample: expected a 1-D array of times in seconds");
  const py::ssize_t n = ts.shape(0);
  auto shape3 = std::vector<py::ssize_t>{n, 3};
  Array pos(shape3), vel(shape3), acc(shape3), jerk(shape3), snap(shape3), omega(shape3), yaw(n), yaw_rate(n), t(n);
  {
    auto tin = ts.unchecked<1>();
    auto P = pos.mutable_unchecked<2>(), V = vel.mutable_unchecked<2>(), A = acc.mutable_unchecked<2>(), J = jerk.mutable_unchecked<2>(),
         S = snap.mutable_unchecked<2>(), W = omega.mutable_unchecked<2>();
    auto Y = yaw.mutable_unchecked<1>(), YR = yaw_rate.mutable_unchecked<1>(), T = t.mutable_unchecked<1>();
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Output o = outputAt(h.trajectory.state(tin(i)));
      T(i) = tin(i);
      for (py::ssize_t k = 0; k < 3; ++k) {
        P(i, k) = o.pos[k];
        V(i, k) = o.vel[k];
        A(i, k) = o.acc[k];
        J(i, k) = o.jerk[k];
        S(i, k) = o.snap[k];
        W(i, k) = o.omega[k];
      }
      Y(i) = o.yaw;
      YR(i) = o.yaw_rate;
    }
  }
  py::dict d;
  d["t"] = t;
  d["pos"] = pos;
  d["vel"] = vel;
  d["acc"] = acc;
  d["jerk"] = jerk;
  d["snap"] = snap;
  d["yaw"] = yaw;
  d["yaw_rate"] = yaw_rate;
  d["omega"] = omega;
  return d;
}

std::string trajectoryRepr(const TrajectoryHandle& h) {
  std::ostringstream s;
  s << "<cfplan.Trajectory " << h.trajectory.size() << " piece" << (h.trajectory.size() == 1 ? "" : "s") << ", "
    << std::setprecision(6) << h.trajectory.duration_s() << " s";
  if (h.metadata.mission_name) s << ", mission '" << *h.metadata.mission_name << "'";
  s << ">";
  return s.str();
}

/// One blob of a memory plan as Python sees it.
struct PyBlob {
  firmware::Blob blob;
  OutputFormat format;
  TrajectoryHandle pieces;  ///< the blob's pieces (the double-precision curve)
};

struct PyMemoryPlan {
  firmware::MemoryPlan plan;
  std::vector<PyBlob> blobs;
};

PyMemoryPlan memoryPlan(const TrajectoryHandle& h, const std::string& format, std::optional<std::size_t> memory_bytes) {
  const OutputFormat f = parseFormatArg(format, true);
  PyMemoryPlan p;
  {
    py::gil_scoped_release release;
    const firmware::WriteOptions w = writeOptions(h, memory_bytes);
    p.plan = firmware::planMemory(h.trajectory, f, w.memory);
    const Trajectory pieces = f == OutputFormat::kCompressed ? firmware::compressedPieces(h.trajectory) : h.trajectory;
    for (const firmware::Blob& b : p.plan.blobs) {
      std::vector<Segment> segments(pieces.segments().begin() + static_cast<std::ptrdiff_t>(b.first_piece),
                                    pieces.segments().begin() + static_cast<std::ptrdiff_t>(b.first_piece + b.piece_count));
      p.blobs.push_back({b, f, handleFor(Trajectory(std::move(segments)), h.metadata, w.memory.memory_bytes, h.source)});
    }
  }
  return p;
}

}  // namespace

TrajectoryHandle handleFor(const Trajectory& t, const firmware::TrajectoryMetadata& metadata, std::size_t memory_bytes,
                           const std::string& source) {
  TrajectoryHandle h;
  h.trajectory = t;
  h.metadata = metadata;
  h.memory_bytes = memory_bytes;
  h.source = source;
  return h;
}

void bindTrajectory(py::module_& m) {
  py::class_<Output>(m, "TrajectoryOutput", "The flat state at one time (Crazyswarm2's TrajectoryOutput, plus jerk and snap).")
      .def_property_readonly("pos", [](const Output& o) { return vec3(o.pos); }, "position, m")
      .def_property_readonly("vel", [](const Output& o) { return vec3(o.vel); }, "velocity, m/s")
      .def_property_readonly("acc", [](const Output& o) { return vec3(o.acc); }, "acceleration, m/s^2")
      .def_property_readonly("jerk", [](const Output& o) { return vec3(o.jerk); }, "m/s^3")
      .def_property_readonly("snap", [](const Output& o) { return vec3(o.snap); }, "m/s^4")
      .def_readonly("yaw", &Output::yaw, "rad")
      .def_readonly("yaw_rate", &Output::yaw_rate, "rad/s")
      .def_readonly("yaw_acceleration", &Output::yaw_acceleration, "rad/s^2")
      .def_property_readonly("omega", [](const Output& o) { return vec3(o.omega); },
                             "body rates (rad/s) from the flatness map in the firmware's heading convention; the z rate is "
                             "exact (Crazyswarm2's eval approximates it by yaw_rate * z_B.z); NaN in free fall")
      .def("__repr__", [](const Output& o) {
        std::ostringstream s;
        s << std::setprecision(6) << "<cfplan.TrajectoryOutput pos=(" << o.pos.x() << ", " << o.pos.y() << ", " << o.pos.z()
          << ") yaw=" << o.yaw << ">";
        return s.str();
      });

  py::class_<PyPolynomial>(m, "Polynomial", "One axis of a piece: p(t) = sum p[k] t^k, t local seconds (Crazyswarm2's Polynomial).")
      .def_property_readonly("p", [](const PyPolynomial& p) { return coefficients(p.poly); }, "8 coefficients, ascending powers")
      .def("eval", [](const PyPolynomial& p, double t) { return p.poly.evaluate(t); }, py::arg("t"))
      .def("derivative", [](const PyPolynomial& p) { return PyPolynomial{p.poly.derivative()}; })
      .def("__repr__", [](const PyPolynomial& p) {
        std::ostringstream s;
        s << "cfplan.Polynomial([";
        for (std::size_t k = 0; k < p.poly.c.size(); ++k) s << (k ? ", " : "") << p.poly.c[k];
        s << "])";
        return s.str();
      });

  py::class_<PyPiece>(m, "Polynomial4D", "One piece (Crazyswarm2's Polynomial4D): duration and px, py, pz, pyaw in local time.")
      .def_property_readonly("duration", [](const PyPiece& p) { return p.segment.duration_s; }, "s")
      .def_property_readonly("px", [](const PyPiece& p) { return PyPolynomial{p.segment[Axis::kX]}; })
      .def_property_readonly("py", [](const PyPiece& p) { return PyPolynomial{p.segment[Axis::kY]}; })
      .def_property_readonly("pz", [](const PyPiece& p) { return PyPolynomial{p.segment[Axis::kZ]}; })
      .def_property_readonly("pyaw", [](const PyPiece& p) { return PyPolynomial{p.segment[Axis::kYaw]}; })
      .def("eval", [](const PyPiece& p, double t) { return outputAt(p.segment.state(t)); }, py::arg("t"), "at local time t")
      .def("__repr__", [](const PyPiece& p) {
        std::ostringstream s;
        s << "<cfplan.Polynomial4D duration=" << p.segment.duration_s << ">";
        return s.str();
      });

  py::class_<TrajectoryHandle>(m, "Trajectory",
                               "A piecewise polynomial trajectory (pieces of degree 7: x, y, z in m, yaw in rad, local time).\n\n"
                               "Has the attributes Crazyswarm2's uploadTrajectory(id, pieceOffset, traj) reads (`polynomials`,\n"
                               "each with `.duration` and `.px.p`, `.py.p`, `.pz.p`, `.pyaw.p`), so it can be handed to it as it is.")
      .def_static("load", &loadTrajectory, py::arg("path"), py::arg("format") = py::none(),
                  "Reads any trajectory file (.csv, .poly4d/.bin, .compressed/.cbin, .json) or blob manifest (the whole flight);\n"
                  "`format` forces one (as `cfplan check --from`).")
      .def_static("from_csv", [](const std::string& text, const std::string& source) {
        return handleFor(firmware::readCsv(text, source), {}, 4096, source);
      }, py::arg("text"), py::arg("source") = "<csv>", "Parses Crazyswarm CSV text (the header variants cfplan reads).")
      .def_static("from_rows", &fromPieces, py::arg("rows"),
                  "From an (N, 33) array of CSV rows: duration, x0..x7, y0..y7, z0..z7, yaw0..yaw7 (ascending).")
      .def_static("from_bytes", [](const py::bytes& data, const std::string& format, const std::string& source) {
        const OutputFormat f = parseFormatArg(format, false);
        firmware::LoadedTrajectory l = firmware::parseTrajectory(std::string(data), f, source);
        TrajectoryHandle h = handleFor(l.trajectory, l.metadata, 4096, source);
        h.format = f;
        return h;
      }, py::arg("data"), py::arg("format"), py::arg("source") = "<bytes>",
                  "Decodes file contents in a format (poly4d and compressed as the firmware decodes them).")
      .def_property_readonly("duration", [](const TrajectoryHandle& h) { return h.trajectory.duration_s(); }, "s")
      .def("n_pieces", [](const TrajectoryHandle& h) { return h.trajectory.size(); })
      .def("__len__", [](const TrajectoryHandle& h) { return h.trajectory.size(); })
      .def_property_readonly("polynomials", [](const TrajectoryHandle& h) {
        py::list l;
        for (const Segment& s : h.trajectory.segments()) l.append(PyPiece{s});
        return l;
      }, "the pieces as Crazyswarm2's Polynomial4D (a new list on each access)")
      .def_property_readonly("start_times", [](const TrajectoryHandle& h) {
        Array a(static_cast<py::ssize_t>(h.trajectory.size() + 1));
        auto v = a.mutable_unchecked<1>();
        for (std::size_t i = 0; i <= h.trajectory.size(); ++i) v(static_cast<py::ssize_t>(i)) = h.trajectory.startTime(i);
        return a;
      }, "start of every piece and the total duration, s")
      .def_property_readonly("coefficients", [](const TrajectoryHandle& h) {
        Array a({static_cast<py::ssize_t>(h.trajectory.size()), py::ssize_t{firmware::kCsvColumns}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < h.trajectory.size(); ++i) {
          const Segment& s = h.trajectory.segment(i);
          const auto r = static_cast<py::ssize_t>(i);
          v(r, 0) = s.duration_s;
          for (std::size_t axis = 0; axis < kAxisCount; ++axis) {
            for (std::size_t k = 0; k < kPolynomialCoefficients; ++k) v(r, static_cast<py::ssize_t>(1 + 8 * axis + k)) = s.axes[axis].c[k];
          }
        }
        return a;
      }, "(N, 33) rows as the CSV has them: duration, x0..x7, y0..y7, z0..z7, yaw0..yaw7")
      .def("eval", [](const TrajectoryHandle& h, double t) { return outputAt(h.trajectory.state(t)); }, py::arg("t"),
           "The state at time t (s): pos, vel, acc, jerk, snap, yaw, yaw_rate, omega. Before 0 and after the end the end points\n"
           "are held with zero derivatives, as the firmware does.")
      .def("sample", &sample, py::arg("ts"),
           "The states at the times `ts` (1-D array, s): a dict of arrays t, pos, vel, acc, jerk, snap (N, 3), yaw, yaw_rate (N,),\n"
           "omega (N, 3).")
      .def("to_csv", [](const TrajectoryHandle& h) { return firmware::writeCsv(h.trajectory); },
           "Crazyswarm CSV text, byte-identical with the CLI's .csv.")
      .def("to_json", [](const TrajectoryHandle& h) { return firmware::writeJsonTrajectory(h.trajectory, h.metadata); },
           "cfplan's JSON trajectory (full precision, with the vehicle and limits it was planned for).")
      .def("poly4d_bytes", [](const TrajectoryHandle& h) { return serialised(h, OutputFormat::kPoly4d); },
           "The firmware's poly4d table (132 bytes per piece, float32, duration last): the CLI's .poly4d file when the\n"
           "flight fits one blob; memory_plan('poly4d') gives the blobs otherwise.")
      .def("compressed_bytes", [](const TrajectoryHandle& h) { return serialised(h, OutputFormat::kCompressed); },
           "The firmware's compressed table (mm, Bezier control points): the CLI's .compressed file when the flight fits one\n"
           "blob. Raises InputError when the certified deviation exceeds the tolerance.")
      .def("memory_plan", &memoryPlan, py::arg("format") = "poly4d", py::arg("memory_bytes") = py::none(),
           "The blobs to upload, as `cfplan solve` writes them: one when the flight fits the trajectory memory (4096 bytes,\n"
           "or the mission's output.memory_bytes), else double-buffered blobs cut at rests.")
      .def("save", [](const TrajectoryHandle& h, const std::string& path, const std::optional<std::string>& format,
                      std::optional<std::size_t> memory_bytes) {
        std::optional<OutputFormat> f = format ? parseFormatArg(*format, false) : firmware::formatFromExtension(path);
        if (!f) throw InputError(path + ": unknown extension; pass format='poly4d', 'compressed', 'csv', 'json' or 'header'");
        firmware::WriteResult r;
        {
          py::gil_scoped_release release;
          r = firmware::writeTrajectoryFile(path, h.trajectory, *f, writeOptions(h, memory_bytes));
        }
        // As the CLI's warning on stderr: a UserWarning (the files are written).
        if (!r.upload_note.empty() && PyErr_WarnEx(PyExc_UserWarning, (path + ": " + r.upload_note).c_str(), 1) != 0) {
          throw py::error_already_set();  // warnings turned into errors
        }
        std::vector<std::string> files;
        for (const auto& x : r.files) files.push_back(x.path);
        if (r.manifest_path) files.push_back(*r.manifest_path);
        return files;
      }, py::arg("path"), py::arg("format") = py::none(), py::arg("memory_bytes") = py::none(),
           "Writes the file(s) as `cfplan export` does (blobs and a manifest when the flight needs several); returns the paths.\n"
           "Warns (UserWarning) when a blob cannot be uploaded before it starts, as the CLI does.")
      .def("stretched", [](const TrajectoryHandle& h, double scale) {
        if (!(std::isfinite(scale) && scale > 0)) throw InputError("stretched: expected a positive timescale");
        TrajectoryHandle o = h;
        o.trajectory = h.trajectory.stretched(scale);
        o.manifest.reset();
        return o;
      }, py::arg("timescale"), "As flown with the firmware's timescale (> 1 slower).")
      .def("translated", [](const TrajectoryHandle& h, const py::object& offset) {
        TrajectoryHandle o = h;
        o.trajectory = h.trajectory.translated(toVec3(offset, "translated"));
        o.manifest.reset();
        return o;
      }, py::arg("offset"), "Moved by (x, y, z) m, as a relative start flies it.")
      .def_property_readonly("format", [](const TrajectoryHandle& h) -> py::object {
        if (!h.format) return py::none();
        return py::str(formatName(*h.format));
      }, "the format it was read from, or None")
      .def_property_readonly("is_manifest", [](const TrajectoryHandle& h) { return h.manifest.has_value(); })
      .def_property_readonly("mission_name", [](const TrajectoryHandle& h) { return h.metadata.mission_name; })
      .def("__repr__", &trajectoryRepr);

  py::class_<PyBlob>(m, "Blob",
                     "One upload of a memory plan. cflib: write `bytes` at `offset`, then define_trajectory(id, offset, pieces, type).\n"
                     "Crazyswarm2: uploadTrajectory(id, piece_offset, blob.trajectory).")
      .def_property_readonly("id", [](const PyBlob& b) { return b.blob.trajectory_id; }, "trajectory id of define/start")
      .def_property_readonly("offset", [](const PyBlob& b) { return b.blob.upload_offset; }, "byte offset in the trajectory memory")
      .def_property_readonly("piece_offset", [](const PyBlob& b) -> py::object {
        if (b.format != OutputFormat::kPoly4d) return py::none();
        return py::int_(b.blob.upload_offset / firmware::kPoly4dPieceBytes);
      }, "offset in 132-byte pieces (Crazyswarm2's pieceOffset), poly4d only")
      .def_property_readonly("pieces", [](const PyBlob& b) { return b.blob.piece_count; })
      .def_property_readonly("first_piece", [](const PyBlob& b) { return b.blob.first_piece; })
      .def_property_readonly("bytes", [](const PyBlob& b) {
        return py::bytes(reinterpret_cast<const char*>(b.blob.bytes.data()), b.blob.bytes.size());
      }, "the blob as the CLI writes it")
      .def_property_readonly("start_time_s", [](const PyBlob& b) { return b.blob.start_time_s; }, "start in the flight: when the previous blob ends")
      .def_property_readonly("duration_s", [](const PyBlob& b) { return b.blob.duration_s; })
      .def_property_readonly("region", [](const PyBlob& b) { return b.blob.region; })
      .def_property_readonly("upload_after_s", [](const PyBlob& b) { return b.blob.upload_after_s; },
                             "the region is free from this flight time on (None: before take-off)")
      .def_property_readonly("upload_before_s", [](const PyBlob& b) { return b.blob.upload_before_s; })
      .def_property_readonly("type", [](const PyBlob& b) { return b.format == OutputFormat::kCompressed ? 1 : 0; },
                             "define_trajectory's type: 0 poly4d, 1 compressed")
      .def_property_readonly("trajectory", [](const PyBlob& b) { return b.pieces; }, "the blob's pieces as a Trajectory")
      .def("__repr__", [](const PyBlob& b) {
        std::ostringstream s;
        s << "<cfplan.Blob id=" << b.blob.trajectory_id << " offset=" << b.blob.upload_offset << " pieces=" << b.blob.piece_count
          << " bytes=" << b.blob.bytes.size() << " start=" << b.blob.start_time_s << " s>";
        return s.str();
      });

  py::class_<PyMemoryPlan>(m, "MemoryPlan", "Blobs in the Crazyflie's trajectory memory (see export/memory_plan.hpp).")
      .def_property_readonly("format", [](const PyMemoryPlan& p) { return std::string(formatName(p.plan.format)); })
      .def_property_readonly("type", [](const PyMemoryPlan& p) { return p.plan.format == OutputFormat::kCompressed ? 1 : 0; })
      .def_property_readonly("memory_bytes", [](const PyMemoryPlan& p) { return p.plan.options.memory_bytes; })
      .def_property_readonly("blobs", [](const PyMemoryPlan& p) { return p.blobs; })
      .def_property_readonly("regions", [](const PyMemoryPlan& p) {
        std::vector<std::pair<std::size_t, std::size_t>> r;
        for (const auto& x : p.plan.regions) r.emplace_back(x.offset_bytes, x.size_bytes);
        return r;
      }, "(offset, size) in bytes")
      .def_property_readonly("double_buffered", [](const PyMemoryPlan& p) { return p.plan.doubleBuffered(); })
      .def_property_readonly("total_bytes", [](const PyMemoryPlan& p) { return p.plan.totalBytes(); })
      .def("__len__", [](const PyMemoryPlan& p) { return p.blobs.size(); })
      .def("__getitem__", [](const PyMemoryPlan& p, std::size_t i) {
        if (i >= p.blobs.size()) throw py::index_error();
        return p.blobs[i];
      })
      .def("__repr__", [](const PyMemoryPlan& p) {
        std::ostringstream s;
        s << "<cfplan.MemoryPlan " << formatName(p.plan.format) << ", " << p.blobs.size() << " blob" << (p.blobs.size() == 1 ? "" : "s")
          << ", " << p.plan.totalBytes() << " bytes>";
        return s.str();
      });
}

}  // namespace cfplan::python
