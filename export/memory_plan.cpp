#include "export/memory_plan.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "export/poly4d.hpp"

namespace cfplan::firmware {
namespace {

std::size_t roundUpTo4(std::size_t n) { return (n + 3) / 4 * 4; }

void assignSlots(MemoryPlan& plan) {
  const std::size_t region_bytes = roundUpTo4(plan.options.memory_bytes);
  plan.regions = std::clamp<std::size_t>(plan.options.trajectory_memory_bytes / region_bytes, 1, kTrajectorySlots);
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    const std::size_t region = k % plan.regions;
    plan.blobs[k].trajectory_id = static_cast<int>(region);
    plan.blobs[k].upload_offset = region * region_bytes;
  }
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

std::vector<std::pair<std::size_t, std::size_t>> compressedBlobRanges(const CompressedEncoding& whole,
                                                                      std::size_t memory_bytes) {
  const std::size_t overhead = kCompressedStartBytes + kCompressedTerminatorBytes;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  std::size_t first = 0;
  while (first < whole.pieces.size()) {
    std::size_t bytes = overhead;
    std::size_t last = first;
    while (last < whole.pieces.size() && bytes + whole.pieces[last].bytes <= memory_bytes) bytes += whole.pieces[last++].bytes;
    if (last == first) {
      throw InputError("memory budget of " + std::to_string(memory_bytes) + " bytes cannot hold compressed piece " +
                       std::to_string(first) + " (" + std::to_string(overhead + whole.pieces[first].bytes) +
                       " bytes with the start point and terminator)");
    }
    ranges.emplace_back(first, last);
    first = last;
  }
  return ranges;
}

std::size_t poly4dPiecesPerBlob(std::size_t memory_bytes) { return memory_bytes / kPoly4dPieceBytes; }

MemoryPlan planMemory(const Trajectory& trajectory, OutputFormat format, const MemoryPlanOptions& options,
                      const CompressedOptions& compressed) {
  if (trajectory.empty()) throw InputError("memory plan: the trajectory has no pieces");
  MemoryPlan plan;
  plan.format = format;
  plan.options = options;
  const std::size_t budget = options.memory_bytes;
  if (format == OutputFormat::kPoly4d) {
    const std::size_t per_blob = poly4dPiecesPerBlob(budget);
    if (per_blob == 0) {
      throw InputError("memory budget of " + std::to_string(budget) + " bytes is smaller than one poly4d piece (132 bytes)");
    }
    const std::vector<std::uint8_t> all = encodePoly4d(trajectory);
    for (std::size_t first = 0; first < trajectory.size(); first += per_blob) {
      Blob b;
      b.first_piece = first;
      b.piece_count = std::min(per_blob, trajectory.size() - first);
      b.bytes.assign(all.begin() + static_cast<std::ptrdiff_t>(first * kPoly4dPieceBytes),
                     all.begin() + static_cast<std::ptrdiff_t>((first + b.piece_count) * kPoly4dPieceBytes));
      b.start_time_s = trajectory.startTime(first);
      b.duration_s = trajectory.startTime(first + b.piece_count) - b.start_time_s;
      plan.blobs.push_back(std::move(b));
    }
  } else if (format == OutputFormat::kCompressed) {
    // Piece sizes depend only on the Bezier degrees, which come from the original, so one
    // encoding of the whole trajectory tells where to cut.
    // Blobs count the pieces of compressedPieces (long pieces cut for the format).
    const Trajectory pieces = compressedPieces(trajectory);
    const CompressedEncoding whole = planCompressed(pieces, 0, pieces.size(), compressed);
    for (const auto& [first, last] : compressedBlobRanges(whole, budget)) {
      Blob b;
      b.first_piece = first;
      b.piece_count = last - first;
      CompressedEncoding enc = planCompressed(pieces, first, last, compressed);
      requireWithinTolerance(enc, compressed, "compressed blob " + std::to_string(plan.blobs.size()));
      if (enc.bytes.size() > budget) throw LogicError("compressed blob grew past the budget after re-encoding");
      b.bytes = enc.bytes;
      b.start_time_s = enc.start_time_s;
      b.duration_s = enc.duration_s;
      b.compressed = std::move(enc);
      plan.blobs.push_back(std::move(b));
    }
  } else {
    throw InputError(std::string("memory planning applies to poly4d and compressed, not ") + formatName(format));
  }
  assignSlots(plan);
  return plan;
}

std::string manifestJson(const MemoryPlan& plan, const std::vector<std::string>& files) {
  if (files.size() != plan.blobs.size()) throw LogicError("manifestJson: one file name per blob expected");
  nlohmann::ordered_json doc;
  doc["format"] = "cfplan-blob-manifest";
  doc["version"] = 1;
  doc["cfplan_version"] = CFPLAN_VERSION;
  doc["trajectory_format"] = formatName(plan.format);
  doc["firmware_type"] = plan.format == OutputFormat::kPoly4d ? 0 : 1;
  doc["memory_bytes"] = plan.options.memory_bytes;
  doc["trajectory_memory_bytes"] = plan.options.trajectory_memory_bytes;
  doc["regions"] = plan.regions;
  doc["double_buffered"] = plan.regions >= 2;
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
    e["duration_s"] = b.duration_s;
    e["start_time_s"] = b.start_time_s;
    e["trajectory_id"] = b.trajectory_id;
    e["upload_offset"] = b.upload_offset;
    // The define command's n_pieces: used by poly4d, ignored by the firmware for compressed.
    e["n_pieces"] = b.piece_count;
    if (b.compressed) {
      e["position_deviation_bound_m"] = b.compressed->position_deviation_bound_m;
      e["yaw_deviation_bound_rad"] = b.compressed->yaw_deviation_bound_rad;
    }
    blobs.push_back(e);
  }
  doc["blobs"] = blobs;
  return doc.dump(1) + "\n";
}

}  // namespace cfplan::firmware
