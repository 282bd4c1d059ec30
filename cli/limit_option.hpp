#pragma once
// `--limit KEY=VALUE` (check, fit): a limit of the mission's `limits:` by its key.
#include <string>
#include <utility>

#include "core/limits.hpp"

namespace cfplan::cli {

/// Sets the limit named `key` (a key of `limits:`, as parseLimit accepts) to `value`.
void applyLimit(Limits& limits, const std::string& key, double value);
/// "velocity=1.5" -> {"velocity", 1.5}; InputError naming the flag for an unknown key, a
/// value that is not a positive number, a fraction above 1 or a tilt of pi/2 or more.
std::pair<std::string, double> parseLimit(const std::string& text);

}  // namespace cfplan::cli
