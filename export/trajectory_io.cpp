#include "export/trajectory_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/c_header.hpp"
#include "export/firmware_target.hpp"
#include "export/csv.hpp"
#include "export/poly4d.hpp"

namespace cfplan::firmware {
namespace {

std::vector<std::uint8_t> toBytes(const std::string& s) { return {s.begin(), s.end()}; }
std::string toString(const std::vector<std::uint8_t>& b) { return {b.begin(), b.end()}; }

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool isFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

/// Files an earlier solve/export into the same folder, with the same stem and format, may
/// have left: the single file, `<stem>-<k><ext>` blobs (consecutive from 0, and any its
/// manifest lists), its manifest, and a version-1 `<stem>.manifest.json` of this format.
/// Only names cfplan itself writes are candidates, never what a manifest lists otherwise.
std::vector<std::string> earlierOutputs(const std::string& path, OutputFormat format) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path folder = p.parent_path();
  const std::string stem = p.stem().string(), ext = p.extension().string();
  std::set<std::string> names;
  names.insert(p.filename().string());
  auto blob = [&](std::size_t k) { return stem + "-" + std::to_string(k) + ext; };
  for (std::size_t k = 0; isFile(folder / blob(k)); ++k) names.insert(blob(k));
  const std::string manifest = manifestPathFor(path, format);
  if (isFile(manifest)) {
    names.insert(fs::path(manifest).filename().string());
    try {
      for (const std::string& n : manifestFileNames(readFile(manifest))) {
        const std::string head = stem + "-";
        const bool blob_name = n.size() > head.size() + ext.size() && n.compare(0, head.size(), head) == 0 &&
                               n.compare(n.size() - ext.size(), ext.size(), ext) == 0 &&
                               std::all_of(n.begin() + static_cast<std::ptrdiff_t>(head.size()),
                                           n.end() - static_cast<std::ptrdiff_t>(ext.size()),
                                           [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
        if (blob_name) names.insert(n);
      }
    } catch (const Error&) {
      // An unreadable old manifest is replaced anyway; its blobs were found by name above.
    }
  }
  const fs::path legacy = folder / (stem + ".manifest.json");
  if (isFile(legacy)) {
    try {
      const std::string text = readFile(legacy.string());
      if (manifestTrajectoryFormat(text) == formatName(format)) names.insert(legacy.filename().string());
    } catch (const Error&) {
      // Not a manifest cfplan can read: not one of ours to remove.
    }
  }
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (isFile(folder / n)) out.push_back((folder / n).lexically_normal().string());
  }
  return out;
}

}  // namespace

std::optional<OutputFormat> formatFromExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".csv") return OutputFormat::kCsv;
  if (ext == ".bin" || ext == ".poly4d") return OutputFormat::kPoly4d;
  if (ext == ".cbin" || ext == ".compressed") return OutputFormat::kCompressed;
  if (ext == ".json") return OutputFormat::kJson;
  if (ext == ".h" || ext == ".hpp") return OutputFormat::kHeader;
  return std::nullopt;
}

void requireFlyableDuration(const Trajectory& trajectory, const std::string& source) {
  if (trajectory.duration_s() > kMaxFlightDuration_s) {
    std::ostringstream s;
    s << source << ": the trajectory lasts " << std::setprecision(6) << trajectory.duration_s() << " s, more than the "
      << kMaxFlightDuration_s / 3600.0 << " h any reader accepts (the firmware's float32 clock; a battery lasts minutes)";
    throw InputError(s.str());
  }
}

LoadedTrajectory parseTrajectory(const std::string& bytes, OutputFormat format, const std::string& source) {
  LoadedTrajectory out;
  out.format = format;
  switch (format) {
    case OutputFormat::kPoly4d: out.trajectory = decodePoly4d(toBytes(bytes), source); break;
    case OutputFormat::kCompressed: out.trajectory = decodeCompressed(toBytes(bytes), source); break;
    case OutputFormat::kCsv: out.trajectory = readCsv(bytes, source); break;
    case OutputFormat::kJson: {
      JsonTrajectory j = readJsonTrajectory(bytes, source);
      out.trajectory = std::move(j.trajectory);
      out.metadata = std::move(j.metadata);
      break;
    }
    case OutputFormat::kHeader:
      throw InputError(source + ": a C header cannot be read back; read the csv, json or poly4d file instead");
  }
  requireFlyableDuration(out.trajectory, source);
  return out;
}

LoadedTrajectory readTrajectoryFile(const std::string& path, std::optional<OutputFormat> forced) {
  const std::optional<OutputFormat> format = forced ? forced : formatFromExtension(path);
  if (!format) {
    throw InputError(path + ": cannot tell the format from the extension `" + lowerExtension(path) +
                     "` (expected .csv, .bin, .poly4d, .cbin, .json); use --from FORMAT");
  }
  const std::string content = readFile(path);
  if (*format == OutputFormat::kJson &&
      (isManifestName(path) || (content.find("cfplan-blob-manifest") != std::string::npos && looksLikeManifest(content)))) {
    LoadedTrajectory out;
    out.manifest = readManifest(path, content);
    out.trajectory = out.manifest->flight;
    out.format = out.manifest->format;
    requireFlyableDuration(out.trajectory, path);
    return out;
  }
  return parseTrajectory(content, *format, path);
}

std::string manifestPathFor(const std::string& path, OutputFormat format) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "." + formatName(format) + ".manifest.json")).string();
}

std::string serialiseTrajectory(const Trajectory& trajectory, OutputFormat format, const WriteOptions& options) {
  if (trajectory.empty()) throw InputError("the trajectory has no pieces");
  switch (format) {
    case OutputFormat::kPoly4d: return toString(encodePoly4d(trajectory));
    case OutputFormat::kCompressed: return toString(encodeCompressed(trajectory, options.compressed).bytes);
    case OutputFormat::kCsv: return writeCsv(trajectory);
    case OutputFormat::kJson: return writeJsonTrajectory(trajectory, options.metadata);
    case OutputFormat::kHeader: return writeCHeader(trajectory, options.metadata, options.header_symbol, options.memory);
  }
  throw LogicError("serialiseTrajectory: unknown format");
}

WriteResult stageTrajectoryFile(StagedFiles& staged, const std::string& path, const Trajectory& trajectory, OutputFormat format,
                                const WriteOptions& options) {
  WriteResult result;
  if (format != OutputFormat::kPoly4d && format != OutputFormat::kCompressed) {
    const std::string content = serialiseTrajectory(trajectory, format, options);
    staged.stage(path, content);
    result.files.push_back({path, format, content.size()});
    return result;
  }
  MemoryPlanOptions memory = options.memory;
  if (memory.source.empty()) memory.source = path;
  const MemoryPlan plan = planMemory(trajectory, format, memory, options.compressed);
  result.blobs = plan.blobs.size();
  for (const auto& b : plan.blobs) result.blob_starts_s.push_back(b.start_time_s);
  result.upload_note = lateStartNote(lateStarts(result.blob_starts_s, memory.upload_margin_s), memory.upload_margin_s);
  if (format == OutputFormat::kCompressed) {
    result.position_deviation_bound_m = plan.positionDeviationBound_m();
    result.yaw_deviation_bound_rad = plan.yawDeviationBound_rad();
    // What the target release would fly: refused before anything is staged.
    std::vector<Segment> decoded;
    for (const Blob& b : plan.blobs) {
      const Trajectory part = decodeCompressed(b.bytes, path);
      decoded.insert(decoded.end(), part.segments().begin(), part.segments().end());
    }
    const Trajectory table(std::move(decoded));
    if (const auto problem = firmwareProblem(table, format, memory.firmware)) throw InputError(memory.source + ": " + *problem);
    result.requires_firmware = plan.requires_firmware;
    if (plan.requires_firmware) result.firmware_note = requirementNote(*plan.requires_firmware, yawUse(table));
  }
  const std::filesystem::path p(path);
  std::vector<std::string> paths;
  std::vector<std::string> names;  // as written in the manifest: beside it
  if (plan.blobs.size() == 1) {
    paths.push_back(path);
    names.push_back(p.filename().string());
  } else {
    for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
      const std::string name = p.stem().string() + "-" + std::to_string(k) + p.extension().string();
      paths.push_back((p.parent_path() / name).string());
      names.push_back(name);
    }
  }
  const bool with_manifest = plan.blobs.size() > 1 || options.always_write_manifest;
  const std::string manifest = manifestPathFor(path, format);
  // The files an earlier run left that this one does not replace go when it commits.
  for (const std::string& old : earlierOutputs(path, format)) staged.removeOnCommit(old);
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    staged.stage(paths[k], toString(plan.blobs[k].bytes));
    result.files.push_back({paths[k], format, plan.blobs[k].bytes.size()});
  }
  if (with_manifest) {
    staged.stage(manifest, manifestJson(plan, names));
    result.manifest_path = manifest;
  }
  return result;
}

WriteResult writeTrajectoryFile(const std::string& path, const Trajectory& trajectory, OutputFormat format,
                                const WriteOptions& options) {
  StagedFiles staged;
  WriteResult result = stageTrajectoryFile(staged, path, trajectory, format, options);
  staged.commit();
  return result;
}

}  // namespace cfplan::firmware
