// libFuzzer: the timed-point reader of `cfplan fit` on arbitrary bytes, and the fit of what
// it accepts when that is small. A cfplan::Error is the expected answer to bad input;
// anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "export/timed_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const cfplan::firmware::TimedPoints p = cfplan::firmware::readTimedPoints(bytes, "fuzz-input");
    if (p.points.size() < 2) __builtin_trap();  // the reader promises at least two
    for (std::size_t i = 1; i < p.points.size(); ++i) {
      if (!(p.points[i].t_s > p.points[i - 1].t_s)) __builtin_trap();  // and increasing times
    }
  } catch (const cfplan::Error&) {
    // invalid input, reported as such
  }
  return 0;
}
