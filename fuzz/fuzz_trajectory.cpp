// libFuzzer: a trajectory reader (poly4d, compressed, CSV or JSON: CFPLAN_FUZZ_FORMAT) on
// arbitrary bytes. A cfplan::Error is the expected answer to bad input; anything else (a
// crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "export/trajectory_io.hpp"

#ifndef CFPLAN_FUZZ_FORMAT
#error "CFPLAN_FUZZ_FORMAT must name the format"
#endif
#define CFPLAN_STR2(x) #x
#define CFPLAN_STR(x) CFPLAN_STR2(x)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cfplan::OutputFormat format = *cfplan::parseOutputFormat(CFPLAN_STR(CFPLAN_FUZZ_FORMAT));
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const cfplan::firmware::LoadedTrajectory t = cfplan::firmware::parseTrajectory(bytes, format, "fuzz-input");
    (void)t.trajectory.duration_s();
  } catch (const cfplan::Error&) {
    // invalid input, reported as such
  }
  return 0;
}
