# cfplan_planner: the planning pipeline as stages (world and routes, order, knots,
# candidates, collision repair, firmware tables, verification). No external library of its
# own: it composes geometry/, solvers/ and export/ and speaks cfplan's types.
file(GLOB CFPLAN_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_planner STATIC ${CFPLAN_PLANNER_SOURCES})
add_library(cfplan::planner ALIAS cfplan_planner)
target_link_libraries(cfplan_planner PUBLIC cfplan_core cfplan_geometry cfplan_solvers cfplan_export PRIVATE cfplan_warnings)
