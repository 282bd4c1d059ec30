#pragma once
// A trajectory piece as the Crazyflie holds it in RAM (`struct poly4d`): float32
// coefficients, and the float arithmetic the firmware evaluates it with.
#include <array>
#include <vector>

#include "core/trajectory.hpp"

namespace cfplan::firmware {

/// Ascending float32 coefficients in local seconds for x, y, z (m) and yaw (rad).
struct FirmwarePiece {
  std::array<std::array<float, 8>, 4> axes{};
  float duration_s = 0.0f;
};

/// Horner's rule in float, term by term as `polyval` in pptraj.c, so that host-side values
/// (notably the compressed format's carried piece ends) match the drone to a few ulp.
float firmwarePolyval(const std::array<float, 8>& p, float t);

/// The value of every axis at the end of the piece, as the firmware computes it.
std::array<float, 4> firmwareEndValues(const FirmwarePiece& piece);

/// The piece with its float coefficients widened to double (exactly).
Segment toSegment(const FirmwarePiece& piece);

/// Float pieces widened to a Trajectory (throws InputError if a duration is not positive).
Trajectory toTrajectory(const std::vector<FirmwarePiece>& pieces);

}  // namespace cfplan::firmware
