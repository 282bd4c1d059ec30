// libFuzzer: the mesh parser for one format (CFPLAN_FUZZ_EXTENSION) on arbitrary bytes. The
// parser works on the bytes, so no temporary file is needed. Valid soups must hold only
// in-range indices: CGAL's repair, which comes next in readMesh, trusts them.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "geometry/mesh_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const cfplan::geometry::PolygonSoup soup = cfplan::geometry::parsePolygonSoup(
        std::string_view(reinterpret_cast<const char*>(data), size), CFPLAN_FUZZ_EXTENSION, "fuzz-input");
    for (const auto& polygon : soup.polygons) {
      if (polygon.size() < 3) std::abort();
      for (std::size_t i : polygon) {
        if (i >= soup.points.size()) std::abort();
      }
    }
  } catch (const cfplan::Error&) {
    // invalid input, reported as such
  }
  return 0;
}
