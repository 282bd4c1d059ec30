#pragma once
// What the Crazyflie flies: the firmware tables of a trajectory, decoded as its firmware
// decodes them, and the oracle that certifies them.
#include <vector>

#include "core/mission.hpp"
#include "core/trajectory.hpp"
#include "solvers/time_allocation.hpp"

namespace cfplan::planner {

/// The poly4d or compressed table of `trajectory` as the firmware decodes it, blob by blob
/// (with the mission's memory size). Throws InputError when the format cannot hold it.
Trajectory asFlown(const Trajectory& trajectory, OutputFormat format, const Mission& mission);

/// The worst peak-to-limit ratio of the decoded tables of every firmware format the
/// mission writes (1e6 when a format cannot hold the trajectory); 0 when it writes none.
solvers::FeasibilityOracle firmwareOracle(const Mission& mission);

/// Where the decoded tables of every firmware format the mission writes break a limit:
/// the witness times (s) of the failing segments and joins, in flight time; empty when
/// they all certify. Throws InputError when a format cannot hold the trajectory.
std::vector<double> firmwareFailureTimes(const Trajectory& trajectory, const Mission& mission);

}  // namespace cfplan::planner
