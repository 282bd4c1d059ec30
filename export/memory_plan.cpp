#include "export/memory_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "export/firmware_target.hpp"
#include "export/poly4d.hpp"

namespace cfplan::firmware {
namespace {

std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string named(const MemoryPlanOptions& options) { return options.source.empty() ? std::string() : options.source + ": "; }

/// |d^order p / dt^order| at t is within the tolerance of zero. The scale is the sum of
/// the magnitudes of the terms, which is what float rounding of the coefficients is
/// relative to.
bool derivativeNegligible(const Polynomial& p, double t, int order, const RestTolerance& tol) {
  double value = 0.0, scale = 0.0;
  for (int k = order; k < kPolynomialCoefficients; ++k) {
    double factor = 1.0;
    for (int m = 0; m < order; ++m) factor *= static_cast<double>(k - m);
    const double term = factor * p.c[static_cast<std::size_t>(k)] * std::pow(t, k - order);
    value += term;
    scale += std::abs(term);
  }
  return std::abs(value) <= tol.absolute + tol.relative * scale;
}

bool atRest(const Segment& s, double t, const RestTolerance& tol) {
  for (const Polynomial& p : s.axes) {
    for (int order = 1; order <= 3; ++order) {
      if (!derivativeNegligible(p, t, order, tol)) return false;
    }
  }
  return true;
}

/// Blob k in region k mod 2 under id k mod 2, at the region's start, with its upload window:
/// upload_margin_s after blob k - 1's start, so that blob k - 2, the active trajectory until
/// that start is processed, is never overwritten under the vehicle.
void assignLayout(MemoryPlan& plan) {
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    Blob& b = plan.blobs[k];
    b.region = k % plan.regions.size();
    b.trajectory_id = static_cast<int>(b.region);
    b.upload_offset = plan.regions[b.region].offset_bytes;
    b.upload_before_s = b.start_time_s;
    if (k >= 2) b.upload_after_s = plan.blobs[k - 1].start_time_s + plan.options.upload_margin_s;
  }
}

[[noreturn]] void refuseSplit(OutputFormat format, const MemoryPlanOptions& options, const Trajectory& pieces, const BlobSplit& split,
                              std::size_t capacity, std::size_t overhead) {
  const PieceRange r = *split.stuck;
  const std::string what = named(options) + formatName(format) + ": ";
  if (split.piece_too_big) {
    throw InputError(what + "piece " + std::to_string(r.first) + " does not fit a region of " + std::to_string(capacity) +
                     " bytes (half of the " + std::to_string(options.memory_bytes) +
                     "-byte trajectory memory, with " + std::to_string(overhead) + " bytes of start point and terminator)");
  }
  // Why refuse instead of cutting anyway: at a hand-over the firmware holds the end point
  // of the finished blob at zero velocity until the next start command arrives. Cut while
  // moving, any latency is a velocity step of the full speed (1.16 m/s measured on the
  // inventory mission), a jump the certificate never saw. `solve` places the rests itself.
  throw InputError(what + "the flight needs " + std::to_string(capacity) + "-byte blobs (half of the " +
                   std::to_string(options.memory_bytes) + "-byte trajectory memory, double-buffered), but pieces " +
                   std::to_string(r.first) + ".." + std::to_string(r.last - 1) + " (t = " + seconds(pieces.startTime(r.first)) +
                   " .. " + seconds(pieces.startTime(r.last)) +
                   " s), as much as one blob holds, have no join where the vehicle is at rest (v = a = j = 0); a hand-over "
                   "while moving would be a velocity jump when the next blob starts late. Plan the flight with stops (cfplan "
                   "solve places them), or use a larger --memory-bytes if the firmware has more trajectory memory");
}

}  // namespace

std::size_t MemoryPlan::totalBytes() const {
  std::size_t sum = 0;
  for (const auto& b : blobs) sum += b.bytes.size();
  return sum;
}

double MemoryPlan::positionDeviationBound_m() const {
  double worst = 0.0;
  for (const auto& b : blobs) {
    if (b.compressed) worst = std::max(worst, b.compressed->position_deviation_bound_m);
  }
  return worst;
}

double MemoryPlan::yawDeviationBound_rad() const {
  double worst = 0.0;
  for (const auto& b : blobs) {
    if (b.compressed) worst = std::max(worst, b.compressed->yaw_deviation_bound_rad);
  }
  return worst;
}

std::vector<LateStart> lateStarts(const std::vector<double>& blob_starts_s, double upload_margin_s) {
  std::vector<LateStart> late;
  for (std::size_t k = 2; k < blob_starts_s.size(); ++k) {  // blobs 0 and 1: regions free before take-off
    const double opens = blob_starts_s[k - 1] + upload_margin_s;
    // (A microsecond of slack: the times are sums of piece durations, rounded.)
    if (opens > blob_starts_s[k] + 1e-6) late.push_back({k, blob_starts_s[k], opens});
  }
  return late;
}

std::string lateStartNote(const std::vector<LateStart>& late, double upload_margin_s) {
  if (late.empty()) return "";
  // Each hand-over's extra hover is the margin less the blob before it, whatever came
  // before (every later time moves by the same amount): the delays add up.
  const LateStart* worst = &late.front();
  double total_s = 0.0;
  for (const LateStart& l : late) {
    if (l.late_s() > worst->late_s()) worst = &l;
    total_s += l.late_s();
  }
  std::string blobs;
  for (std::size_t i = 0; i < late.size() && i < 5; ++i) blobs += (i ? ", " : "") + std::to_string(late[i].blob);
  if (late.size() > 5) blobs += ", ...";
  const bool one = late.size() == 1;
  return std::to_string(late.size()) + (one ? " blob (" : " blobs (") + blobs + ") cannot be uploaded before " +
         (one ? "it starts" : "they start") + ": the blob before " + (one ? "it" : "each") + " flies for less than the " +
         seconds(upload_margin_s) + " s upload margin, so the host starts " + (one ? "it" : "them") +
         " late, hovering at the hand-over (at rest) up to " + seconds(worst->late_s()) + " s longer (blob " +
         std::to_string(worst->blob) + " at t = " + seconds(worst->start_s) +
         " s); everything after flies later than planned, the end by " + seconds(total_s) +
         " s. Longer blobs (fewer rests, or slower pieces) avoid it";
}

std::size_t poly4dPiecesPerBlob(std::size_t memory_bytes) { return memory_bytes / kPoly4dPieceBytes; }

std::size_t poly4dPiecesPerRegion(std::size_t memory_bytes) { return poly4dPiecesPerBlob(memory_bytes / kDoubleBufferRegions); }

std::vector<MemoryRegion> doubleBufferRegions(OutputFormat format, std::size_t memory_bytes) {
  const std::size_t size = format == OutputFormat::kPoly4d ? poly4dPiecesPerRegion(memory_bytes) * kPoly4dPieceBytes
                                                           : memory_bytes / kDoubleBufferRegions / 4 * 4;
  std::vector<MemoryRegion> regions;
  for (std::size_t r = 0; r < kDoubleBufferRegions; ++r) regions.push_back({r * size, size});
  return regions;
}

bool isRestJoin(const Trajectory& trajectory, std::size_t join, const RestTolerance& tolerance) {
  if (join + 1 >= trajectory.size()) throw LogicError("isRestJoin: join " + std::to_string(join) + " out of range");
  const Segment& left = trajectory.segment(join);
  return atRest(left, left.duration_s, tolerance) && atRest(trajectory.segment(join + 1), 0.0, tolerance);
}

std::vector<bool> restJoins(const Trajectory& trajectory, const RestTolerance& tolerance) {
  std::vector<bool> out;
  for (std::size_t j = 0; j + 1 < trajectory.size(); ++j) out.push_back(isRestJoin(trajectory, j, tolerance));
  return out;
}

BlobSplit splitAtJoins(const std::vector<std::size_t>& piece_bytes, const std::vector<bool>& may_cut_after,
                       std::size_t overhead_bytes, std::size_t capacity_bytes) {
  const std::size_t n = piece_bytes.size();
  if (n > 0 && may_cut_after.size() != n - 1) throw LogicError("splitAtJoins: one flag per join expected");
  BlobSplit split;
  std::size_t first = 0;
  while (first < n) {
    std::size_t bytes = overhead_bytes;
    std::size_t reach = first;  // pieces [first, reach) fit one blob
    while (reach < n && bytes + piece_bytes[reach] <= capacity_bytes) bytes += piece_bytes[reach++];
    if (reach == first) {
      split.stuck = PieceRange{first, first + 1};
      split.piece_too_big = true;
      return split;
    }
    if (reach == n) {
      split.blobs.push_back({first, n});
      return split;
    }
    // The last permitted cut within reach packs this blob fullest.
    std::size_t last = reach;
    while (last > first && !may_cut_after[last - 1]) --last;
    if (last == first) {
      split.stuck = PieceRange{first, reach};
      return split;
    }
    split.blobs.push_back({first, last});
    first = last;
  }
  return split;
}

std::vector<std::size_t> poly4dRestJoins(std::size_t pieces, std::size_t memory_bytes) {
  std::vector<std::size_t> joins;
  const std::size_t per_region = poly4dPiecesPerRegion(memory_bytes);
  if (pieces <= poly4dPiecesPerBlob(memory_bytes) || per_region == 0) return joins;
  for (std::size_t end = per_region; end < pieces; end += per_region) joins.push_back(end - 1);
  return joins;
}

BlobLayout layoutBlobs(const Trajectory& pieces, const std::vector<std::size_t>& piece_bytes, std::size_t overhead_bytes,
                       OutputFormat format, const MemoryPlanOptions& options) {
  std::size_t total = overhead_bytes;
  for (std::size_t b : piece_bytes) total += b;
  BlobLayout layout;
  if (total <= options.memory_bytes) {
    layout.regions = {{0, options.memory_bytes}};
    layout.blobs.push_back({0, piece_bytes.size()});
    return layout;
  }
  layout.regions = doubleBufferRegions(format, options.memory_bytes);
  const std::size_t capacity = layout.regions[0].size_bytes;
  const BlobSplit split = splitAtJoins(piece_bytes, restJoins(pieces), overhead_bytes, capacity);
  if (split.stuck) refuseSplit(format, options, pieces, split, capacity, overhead_bytes);
  layout.blobs = split.blobs;
  return layout;
}

MemoryPlan planMemory(const Trajectory& trajectory, OutputFormat format, const MemoryPlanOptions& options,
                      const CompressedOptions& compressed) {
  if (trajectory.empty()) throw InputError(named(options) + "memory plan: the trajectory has no pieces");
  if (format != OutputFormat::kPoly4d && format != OutputFormat::kCompressed) {
    throw InputError(std::string("memory planning applies to poly4d and compressed, not ") + formatName(format));
  }
  if (!std::isfinite(options.timescale) || options.timescale <= 0) {
    throw InputError(named(options) + "timescale " + seconds(options.timescale) + ": expected a positive number");
  }
  if (format == OutputFormat::kCompressed && options.timescale != 1.0) {
    throw InputError(named(options) + "compressed: timescale " + seconds(options.timescale) +
                     ": the firmware starts compressed trajectories only at timescale 1 (ENOEXEC otherwise); use poly4d");
  }
  if (!std::isfinite(options.upload_margin_s) || options.upload_margin_s < 0) {
    throw LogicError("planMemory: upload margin must be a number >= 0");
  }
  MemoryPlan plan;
  plan.format = format;
  plan.options = options;
  const std::size_t memory = options.memory_bytes;
  const double scale = options.timescale;

  // Piece sizes, the blob overhead, and whether the whole flight fits one blob.
  Trajectory pieces = trajectory;
  std::vector<std::size_t> piece_bytes;
  std::size_t overhead = 0;
  std::optional<CompressedEncoding> whole;
  std::vector<std::uint8_t> poly4d;
  if (format == OutputFormat::kPoly4d) {
    if (poly4dPiecesPerBlob(memory) == 0) {
      throw InputError(named(options) + "memory of " + std::to_string(memory) +
                       " bytes is smaller than one poly4d piece (132 bytes)");
    }
    poly4d = encodePoly4d(trajectory);
    piece_bytes.assign(trajectory.size(), kPoly4dPieceBytes);
  } else {
    // Piece sizes depend only on the Bezier degrees, which come from the original, so one
    // encoding of the whole trajectory tells where to cut. Blobs count the pieces of
    // compressedPieces (long pieces cut for the format).
    pieces = compressedPieces(trajectory);
    whole = planCompressed(pieces, 0, pieces.size(), compressed);
    overhead = kCompressedStartBytes + kCompressedTerminatorBytes;
    for (const auto& p : whole->pieces) piece_bytes.push_back(p.bytes);
  }
  const BlobLayout layout = layoutBlobs(pieces, piece_bytes, overhead, format, options);
  plan.regions = layout.regions;
  const std::vector<PieceRange>& ranges = layout.blobs;
  for (const PieceRange& r : ranges) {
    Blob b;
    b.first_piece = r.first;
    b.piece_count = r.size();
    if (format == OutputFormat::kPoly4d) {
      b.bytes.assign(poly4d.begin() + static_cast<std::ptrdiff_t>(r.first * kPoly4dPieceBytes),
                     poly4d.begin() + static_cast<std::ptrdiff_t>(r.last * kPoly4dPieceBytes));
      b.start_time_s = trajectory.startTime(r.first) * scale;
      b.duration_s = trajectory.startTime(r.last) * scale - b.start_time_s;
    } else {
      CompressedEncoding enc = ranges.size() == 1 ? *whole : planCompressed(pieces, r.first, r.last, compressed);
      const std::string what = named(options) + (ranges.size() == 1 ? std::string("compressed")
                                                                      : "compressed blob " + std::to_string(plan.blobs.size()));
      requireWithinTolerance(enc, compressed, what);
      if (enc.bytes.size() > plan.regions[0].size_bytes) throw LogicError("compressed blob grew past its region after re-encoding");
      b.bytes = enc.bytes;
      b.start_time_s = enc.start_time_s;
      b.duration_s = enc.duration_s;
      b.compressed = std::move(enc);
      if (!plan.requires_firmware) plan.requires_firmware = requiredFirmware(decodeCompressed(b.bytes, formatName(format)), format);
    }
    plan.blobs.push_back(std::move(b));
  }
  assignLayout(plan);
  return plan;
}

std::string manifestJson(const MemoryPlan& plan, const std::vector<std::string>& files) {
  if (files.size() != plan.blobs.size()) throw LogicError("manifestJson: one file name per blob expected");
  nlohmann::ordered_json doc;
  doc["format"] = "cfplan-blob-manifest";
  doc["version"] = kManifestVersion;
  doc["cfplan_version"] = CFPLAN_VERSION;
  doc["trajectory_format"] = formatName(plan.format);
  doc["firmware_type"] = plan.format == OutputFormat::kPoly4d ? 0 : 1;
  doc["memory_bytes"] = plan.options.memory_bytes;
  doc["double_buffered"] = plan.doubleBuffered();
  // Every time below is flight time at this timescale, the one to pass to startTrajectory.
  doc["timescale"] = plan.options.timescale;
  // Wait this long after sending blob k's start before uploading blob k + 1 (into the
  // region of blob k - 1, which stays active until that start is processed).
  doc["upload_margin_s"] = plan.options.upload_margin_s;
  doc["firmware_target"] = plan.options.firmware.text();
  doc["requires_firmware"] = plan.requires_firmware ? nlohmann::ordered_json(plan.requires_firmware->text()) : nlohmann::ordered_json();
  auto regions = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < plan.regions.size(); ++r) {
    regions.push_back({{"index", r}, {"offset", plan.regions[r].offset_bytes}, {"bytes", plan.regions[r].size_bytes}});
  }
  doc["regions"] = regions;
  double total = 0.0;
  std::size_t pieces = 0;
  for (const auto& b : plan.blobs) {
    total += b.duration_s;
    pieces += b.piece_count;
  }
  doc["pieces"] = pieces;
  doc["duration_s"] = total;
  if (plan.format == OutputFormat::kCompressed) {
    doc["position_deviation_bound_m"] = plan.positionDeviationBound_m();
    doc["yaw_deviation_bound_rad"] = plan.yawDeviationBound_rad();
  }
  auto blobs = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    const Blob& b = plan.blobs[k];
    nlohmann::ordered_json e;
    e["index"] = k;
    e["file"] = files[k];
    e["format"] = formatName(plan.format);
    e["bytes"] = b.bytes.size();
    e["pieces"] = b.piece_count;
    e["first_piece"] = b.first_piece;
    e["region"] = b.region;
    e["trajectory_id"] = b.trajectory_id;
    e["upload_offset"] = b.upload_offset;
    // The define command's n_pieces: used by poly4d, ignored by the firmware for compressed.
    e["n_pieces"] = b.piece_count;
    e["start_time_s"] = b.start_time_s;
    e["duration_s"] = b.duration_s;
    e["upload_after_s"] = b.upload_after_s ? nlohmann::ordered_json(*b.upload_after_s) : nlohmann::ordered_json();
    e["upload_before_s"] = b.upload_before_s;
    if (b.compressed) {
      e["position_deviation_bound_m"] = b.compressed->position_deviation_bound_m;
      e["yaw_deviation_bound_rad"] = b.compressed->yaw_deviation_bound_rad;
    }
    blobs.push_back(e);
  }
  doc["blobs"] = blobs;
  return doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace cfplan::firmware
