// libFuzzer: the mission reader (YAML) on arbitrary text. parseMission takes the text, so no
// temporary file is needed; mesh paths inside resolve against the current folder, where the
// corpus' meshes are not, so they are reported missing (the mesh parsers have their own targets).
#include <cstddef>
#include <cstdint>
#include <string>

#include "cli/mission_reader.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cfplan::cli::MissionReadResult r = cfplan::cli::parseMission(text, "fuzz-input.yaml");
    (void)r.diagnostics.format();
  } catch (const cfplan::Error&) {
    // invalid input, reported as such
  }
  return 0;
}
