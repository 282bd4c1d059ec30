#pragma once
// The scripts a report carries inline: Debian's three.js (libjs-three) and the page's own.
#include <string_view>

namespace cfplan::report {

std::string_view threeJs();
std::string_view reportPageJs();

}  // namespace cfplan::report
