#pragma once
// Mission points against the obstacles: a point the vehicle cannot occupy is an input error.
#include "core/diagnostics.hpp"
#include "core/mission.hpp"
#include "geometry/mesh_units.hpp"
#include "geometry/world.hpp"

namespace cfplan::geometry {

/// An error for every waypoint, the start, or a fixed finish that lies inside an obstacle or
/// nearer to it than vehicle.radius_m + clearance_m, naming the point and the obstacle, with
/// the point's source location and key path ("waypoints[3].position", "start.position",
/// "finish.position"). A warning when a point lies within the bounds of an open mesh, whose
/// inside cannot be told. A point inside or too near a mesh that looks like millimetres
/// gets millimetreMeshHint's question in its error.
Diagnostics checkMissionPoints(const Mission& mission, const CollisionWorld& world);

}  // namespace cfplan::geometry
