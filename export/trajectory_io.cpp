#include "export/trajectory_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/c_header.hpp"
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
  return out;
}

LoadedTrajectory readTrajectoryFile(const std::string& path, std::optional<OutputFormat> forced) {
  const std::optional<OutputFormat> format = forced ? forced : formatFromExtension(path);
  if (!format) {
    throw InputError(path + ": cannot tell the format from the extension `" + lowerExtension(path) +
                     "` (expected .csv, .bin, .poly4d, .cbin, .json); use --from FORMAT");
  }
  return parseTrajectory(readFile(path), *format, path);
}

std::string serialiseTrajectory(const Trajectory& trajectory, OutputFormat format, const WriteOptions& options) {
  if (trajectory.empty()) throw InputError("the trajectory has no pieces");
  switch (format) {
    case OutputFormat::kPoly4d: return toString(encodePoly4d(trajectory));
    case OutputFormat::kCompressed: return toString(encodeCompressed(trajectory, options.compressed).bytes);
    case OutputFormat::kCsv: return writeCsv(trajectory);
    case OutputFormat::kJson: return writeJsonTrajectory(trajectory, options.metadata);
    case OutputFormat::kHeader: return writeCHeader(trajectory, options.metadata, options.header_symbol);
  }
  throw LogicError("serialiseTrajectory: unknown format");
}

WriteResult writeTrajectoryFile(const std::string& path, const Trajectory& trajectory, OutputFormat format,
                                const WriteOptions& options) {
  WriteResult result;
  if (format != OutputFormat::kPoly4d && format != OutputFormat::kCompressed) {
    const std::string content = serialiseTrajectory(trajectory, format, options);
    writeFileAtomically(path, content);
    result.files.push_back({path, format, content.size()});
    return result;
  }
  const MemoryPlan plan = planMemory(trajectory, format, options.memory, options.compressed);
  result.blobs = plan.blobs.size();
  if (format == OutputFormat::kCompressed) {
    result.position_deviation_bound_m = plan.positionDeviationBound_m();
    result.yaw_deviation_bound_rad = plan.yawDeviationBound_rad();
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
  for (std::size_t k = 0; k < plan.blobs.size(); ++k) {
    writeFileAtomically(paths[k], toString(plan.blobs[k].bytes));
    result.files.push_back({paths[k], format, plan.blobs[k].bytes.size()});
  }
  if (plan.blobs.size() > 1 || options.always_write_manifest) {
    const std::string manifest = (p.parent_path() / (p.stem().string() + ".manifest.json")).string();
    writeFileAtomically(manifest, manifestJson(plan, names));
    result.manifest_path = manifest;
  }
  return result;
}

}  // namespace cfplan::firmware
