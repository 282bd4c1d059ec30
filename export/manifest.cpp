#include "export/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/compressed.hpp"
#include "export/detail/json_fields.hpp"
#include "export/poly4d.hpp"

namespace cfplan::firmware {
namespace {

using Json = nlohmann::json;

/// Start times are sums of durations: float32 durations (poly4d) and the ms grid
/// (compressed) agree with the manifest's doubles far inside this.
double timeTolerance_s(double t) { return 1e-6 + 1e-6 * std::abs(t); }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

using Fields = detail::JsonFields;

Trajectory decodeBlob(const std::string& bytes, OutputFormat format, const std::string& source) {
  const std::vector<std::uint8_t> raw(bytes.begin(), bytes.end());
  return format == OutputFormat::kPoly4d ? decodePoly4d(raw, source) : decodeCompressed(raw, source);
}

double largestRate(const Segment& s, double t, int order) {
  return s.position(t, order).norm();
}

}  // namespace

bool isManifestName(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string suffix = ".manifest.json";
  return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool looksLikeManifest(const std::string& content) {
  const Json doc = Json::parse(content, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return false;
  const auto it = doc.find("format");
  return it != doc.end() && it->is_string() && it->get<std::string>() == "cfplan-blob-manifest";
}

std::vector<std::string> manifestFileNames(const std::string& content) {
  std::vector<std::string> out;
  if (!looksLikeManifest(content)) return out;
  const Json doc = Json::parse(content);
  const auto blobs = doc.find("blobs");
  if (blobs == doc.end() || !blobs->is_array()) return out;
  for (const Json& b : *blobs) {
    if (b.is_object() && b.contains("file") && b["file"].is_string()) out.push_back(b["file"].get<std::string>());
  }
  return out;
}

std::string manifestTrajectoryFormat(const std::string& content) {
  if (!looksLikeManifest(content)) return "";
  const Json doc = Json::parse(content);
  const auto it = doc.find("trajectory_format");
  return it != doc.end() && it->is_string() ? it->get<std::string>() : "";
}

std::vector<Handover> handoversOf(const Trajectory& flight, const std::vector<std::size_t>& blob_pieces) {
  std::vector<Handover> out;
  std::size_t end = 0;
  for (std::size_t k = 0; k + 1 < blob_pieces.size(); ++k) {
    end += blob_pieces[k];
    if (end == 0 || end >= flight.size()) throw LogicError("handoversOf: blob piece counts do not match the flight");
    Handover h;
    h.blob = k;
    h.join = end - 1;
    h.time_s = flight.startTime(end);
    const Segment& left = flight.segment(end - 1);
    const Segment& right = flight.segment(end);
    h.speed_mps = std::max(largestRate(left, left.duration_s, 1), largestRate(right, 0.0, 1));
    h.acceleration_mps2 = std::max(largestRate(left, left.duration_s, 2), largestRate(right, 0.0, 2));
    h.at_rest = isRestJoin(flight, h.join);
    out.push_back(h);
  }
  return out;
}

std::vector<LimitCheck> handoverChecks(const ManifestFlight& manifest, const Trajectory& flown) {
  constexpr double kHandoverSpeedLimit_mps = 0.01;
  constexpr double kHandoverAccelerationLimit_mps2 = 0.5;
  std::vector<std::size_t> pieces;
  for (const auto& b : manifest.blobs) pieces.push_back(b.pieces);
  LimitCheck speed{.name = "handover_speed", .limit = kHandoverSpeedLimit_mps, .unit = "m/s"};
  LimitCheck accel{.name = "handover_acceleration", .limit = kHandoverAccelerationLimit_mps2, .unit = "m/s^2"};
  auto worst = [](LimitCheck& c, double value, const Handover& h) {
    if (!(value <= c.peak)) {  // NaN counts as the worst
      c.peak = c.attained = value;
      c.time_s = h.time_s;
      c.segment = h.join;
    }
  };
  for (const Handover& h : handoversOf(flown, pieces)) {
    worst(speed, h.speed_mps, h);
    worst(accel, h.acceleration_mps2, h);
  }
  for (LimitCheck* c : {&speed, &accel}) c->verdict = c->peak <= c->limit ? Verdict::kSatisfied : Verdict::kViolated;
  return {speed, accel};
}

ManifestFlight readManifest(const std::string& path, const std::string& content) {
  const Fields f(path);
  const Json doc = Json::parse(content, nullptr, false);
  if (doc.is_discarded()) throw InputError(path + ": not valid JSON");
  if (!doc.is_object()) throw InputError(path + ": expected a JSON object (a cfplan blob manifest)");
  if (f.text(doc, "format", "") != "cfplan-blob-manifest") f.fail("format", "expected \"cfplan-blob-manifest\"");
  const std::size_t version = f.count(doc, "version", "");
  if (version != 2 && version != static_cast<std::size_t>(kManifestVersion)) {
    f.fail("version", std::to_string(version) + " is not supported (expected 2 or " + std::to_string(kManifestVersion) +
                          "; version 1 manifests put every blob at offset 0 under one id, which cannot be flown blob after "
                          "blob: export the trajectory again)");
  }

  ManifestFlight m;
  m.path = path;
  m.version = static_cast<int>(version);
  if (version >= 3) {
    // Times are flight times at the timescale; the margin is part of every upload window.
    const Json& ts = f.member(doc, "timescale", "timescale");
    if (!ts.is_number() || !std::isfinite(ts.get<double>()) || ts.get<double>() <= 0) {
      f.fail("timescale", "expected a positive number (the firmware's start timescale), got " + ts.dump());
    }
    m.timescale = ts.get<double>();
    m.upload_margin_s = f.seconds(doc, "upload_margin_s", "");
    m.firmware_target = f.text(doc, "firmware_target", "");
    if (!parseFirmwareVersion(*m.firmware_target)) f.fail("firmware_target", std::string("expected ") + kFirmwareVersionExpected);
    const Json& req = f.member(doc, "requires_firmware", "requires_firmware");
    if (!req.is_null()) {
      if (!req.is_string() || !parseFirmwareVersion(req.get<std::string>())) {
        f.fail("requires_firmware", std::string("expected null or ") + kFirmwareVersionExpected + ", got " + req.dump());
      }
      m.requires_firmware = req.get<std::string>();
    }
  }
  const std::string format_name = f.text(doc, "trajectory_format", "");
  const auto format = parseOutputFormat(format_name);
  if (!format || (*format != OutputFormat::kPoly4d && *format != OutputFormat::kCompressed)) {
    f.fail("trajectory_format", "expected poly4d or compressed, got \"" + format_name + "\"");
  }
  m.format = *format;
  if (m.format == OutputFormat::kCompressed && m.timescale != 1.0) {
    f.fail("timescale", number(m.timescale) + " in a compressed manifest: the firmware starts compressed trajectories only at timescale 1");
  }
  const std::size_t type = f.count(doc, "firmware_type", "");
  if (type != (m.format == OutputFormat::kPoly4d ? 0u : 1u)) {
    f.fail("firmware_type", std::to_string(type) + " does not match trajectory_format " + format_name);
  }
  m.memory_bytes = f.count(doc, "memory_bytes", "");
  if (m.memory_bytes == 0) f.fail("memory_bytes", "must be positive");

  // Regions: inside the memory, apart from each other, aligned for the firmware's float reads.
  const Json& regions = f.member(doc, "regions", "regions");
  if (!regions.is_array() || regions.empty()) f.fail("regions", "expected a non-empty list");
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const std::string where = "regions[" + std::to_string(r) + "].";
    if (!regions[r].is_object()) f.fail("regions[" + std::to_string(r) + "]", "expected an object");
    if (f.count(regions[r], "index", where) != r) f.fail(where + "index", "expected " + std::to_string(r));
    MemoryRegion region{f.count(regions[r], "offset", where), f.count(regions[r], "bytes", where)};
    if (m.format == OutputFormat::kPoly4d && region.offset_bytes % 4 != 0) {
      f.fail(where + "offset", std::to_string(region.offset_bytes) + " is not a multiple of 4 (the firmware reads floats there)");
    }
    if (region.offset_bytes + region.size_bytes > m.memory_bytes) {
      f.fail(where + "bytes", "[" + std::to_string(region.offset_bytes) + ", " + std::to_string(region.offset_bytes + region.size_bytes) +
                                  ") leaves the " + std::to_string(m.memory_bytes) + "-byte trajectory memory");
    }
    for (std::size_t q = 0; q < m.regions.size(); ++q) {
      const MemoryRegion& o = m.regions[q];
      if (region.offset_bytes < o.offset_bytes + o.size_bytes && o.offset_bytes < region.offset_bytes + region.size_bytes) {
        f.fail(where + "offset", "[" + std::to_string(region.offset_bytes) + ", " +
                                     std::to_string(region.offset_bytes + region.size_bytes) + ") overlaps regions[" + std::to_string(q) +
                                     "] [" + std::to_string(o.offset_bytes) + ", " + std::to_string(o.offset_bytes + o.size_bytes) + ")");
      }
    }
    m.regions.push_back(region);
  }

  const Json& blobs = f.member(doc, "blobs", "blobs");
  if (!blobs.is_array() || blobs.empty()) f.fail("blobs", "expected a non-empty list");
  if (blobs.size() > 1 && m.regions.size() < 2) {
    f.fail("regions", "one region for " + std::to_string(blobs.size()) +
                          " blobs: the next blob could only be uploaded over the one that is flying");
  }
  std::vector<Segment> segments;
  std::vector<std::size_t> blob_pieces;
  for (std::size_t k = 0; k < blobs.size(); ++k) {
    const std::string where = "blobs[" + std::to_string(k) + "].";
    const Json& e = blobs[k];
    if (!e.is_object()) f.fail("blobs[" + std::to_string(k) + "]", "expected an object");
    if (f.count(e, "index", where) != k) f.fail(where + "index", "expected " + std::to_string(k));
    ManifestBlob b;
    b.file = f.text(e, "file", where);
    b.path = f.fileInFolder(b.file, where + "file");
    const std::string blob_format = f.text(e, "format", where);
    if (blob_format != format_name) f.fail(where + "format", "\"" + blob_format + "\" in a " + format_name + " manifest");
    b.bytes = f.count(e, "bytes", where);
    b.pieces = f.count(e, "pieces", where);
    b.region = f.count(e, "region", where);
    const std::size_t id = f.count(e, "trajectory_id", where);
    b.upload_offset = f.count(e, "upload_offset", where);
    b.start_time_s = f.seconds(e, "start_time_s", where);
    b.duration_s = f.seconds(e, "duration_s", where);

    // The file: present, the size the manifest says, decodable in its format.
    std::string bytes;
    try {
      bytes = readFile(b.path);
    } catch (const InputError& err) {
      f.fail(where + "file", err.what());
    }
    if (bytes.size() != b.bytes) {
      f.fail(where + "bytes", std::to_string(b.bytes) + " but " + b.file + " holds " + std::to_string(bytes.size()) + " bytes");
    }
    try {
      b.trajectory = decodeBlob(bytes, m.format, b.path);
    } catch (const InputError& err) {
      f.fail(where + "file", err.what());
    }
    if (b.trajectory.size() != b.pieces) {
      f.fail(where + "pieces", std::to_string(b.pieces) + " but " + b.file + " holds " + std::to_string(b.trajectory.size()));
    }
    if (f.count(e, "n_pieces", where) != b.pieces) f.fail(where + "n_pieces", "differs from pieces (" + std::to_string(b.pieces) + ")");

    // Memory: the blob inside its region, apart from the blob flying while it is uploaded.
    if (b.region >= m.regions.size()) {
      f.fail(where + "region", std::to_string(b.region) + " does not exist (" + std::to_string(m.regions.size()) + " regions)");
    }
    const MemoryRegion& region = m.regions[b.region];
    if (b.upload_offset < region.offset_bytes || b.upload_offset + b.bytes > region.offset_bytes + region.size_bytes) {
      f.fail(where + "upload_offset", "bytes [" + std::to_string(b.upload_offset) + ", " + std::to_string(b.upload_offset + b.bytes) +
                                          ") leave region " + std::to_string(b.region) + " [" + std::to_string(region.offset_bytes) +
                                          ", " + std::to_string(region.offset_bytes + region.size_bytes) + ")");
    }
    if (m.format == OutputFormat::kPoly4d && b.upload_offset % 4 != 0) {
      f.fail(where + "upload_offset", std::to_string(b.upload_offset) + " is not a multiple of 4 (the firmware reads floats there)");
    }
    if (id >= static_cast<std::size_t>(kTrajectorySlots)) {
      f.fail(where + "trajectory_id", std::to_string(id) + " is not a firmware trajectory id (0..30)");
    }
    b.trajectory_id = static_cast<int>(id);
    if (k > 0) {
      const ManifestBlob& prev = m.blobs.back();
      if (b.region == prev.region) {
        f.fail(where + "region", "region " + std::to_string(b.region) + " is also blob " + std::to_string(k - 1) +
                                     "'s: blob " + std::to_string(k) + " is uploaded while that one flies");
      }
      if (b.trajectory_id == prev.trajectory_id) {
        f.fail(where + "trajectory_id", std::to_string(id) + " is also blob " + std::to_string(k - 1) +
                                            "'s: ids must alternate, since blob " + std::to_string(k) +
                                            " is defined while that one flies");
      }
    }

    // Time: blobs back to back from 0, each as long as its pieces.
    const double expected_start = k == 0 ? 0.0 : m.blobs.back().start_time_s + m.blobs.back().duration_s;
    if (std::abs(b.start_time_s - expected_start) > timeTolerance_s(expected_start)) {
      f.fail(where + "start_time_s", number(b.start_time_s) + " s, but " +
                                         (k == 0 ? std::string("the first blob starts at 0 s")
                                                 : "blob " + std::to_string(k - 1) + " ends at " + number(expected_start) + " s"));
    }
    const double flown_s = b.trajectory.duration_s() * m.timescale;
    if (std::abs(b.duration_s - flown_s) > timeTolerance_s(b.duration_s)) {
      f.fail(where + "duration_s", number(b.duration_s) + " s, but the pieces of " + b.file + " last " + number(flown_s) + " s" +
                                       (m.timescale == 1.0 ? std::string() : " at timescale " + number(m.timescale)));
    }
    const double before = f.seconds(e, "upload_before_s", where);
    if (std::abs(before - b.start_time_s) > timeTolerance_s(before)) {
      f.fail(where + "upload_before_s", number(before) + " s, but the blob starts at " + number(b.start_time_s) + " s");
    }
    const Json& after = f.member(e, "upload_after_s", where + "upload_after_s");
    if (k < 2) {
      if (!after.is_null()) f.fail(where + "upload_after_s", "expected null: the region is free before take-off");
    } else {
      const double a = f.seconds(e, "upload_after_s", where);
      const double open = m.blobs.back().start_time_s + m.upload_margin_s;
      if (std::abs(a - open) > timeTolerance_s(open)) {
        f.fail(where + "upload_after_s", number(a) + " s, but the region is free only once blob " + std::to_string(k - 1) +
                                             "'s start has surely been processed, at " + number(open) + " s (its start plus " +
                                             number(m.upload_margin_s) + " s of upload_margin_s)");
      }
    }
    for (const Segment& s : b.trajectory.segments()) segments.push_back(s);
    blob_pieces.push_back(b.pieces);
    m.blobs.push_back(std::move(b));
  }
  m.flight = Trajectory(std::move(segments));
  if (f.count(doc, "pieces", "") != m.flight.size()) {
    f.fail("pieces", "differs from the blobs' " + std::to_string(m.flight.size()) + " pieces");
  }
  const double total = f.seconds(doc, "duration_s", "");
  if (std::abs(total - m.flight.duration_s() * m.timescale) > timeTolerance_s(total)) {
    f.fail("duration_s", number(total) + " s, but the blobs last " + number(m.flight.duration_s() * m.timescale) + " s");
  }
  m.handovers = handoversOf(m.flight, blob_pieces);
  return m;
}

}  // namespace cfplan::firmware
