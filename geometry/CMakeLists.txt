# cfplan_geometry: the only place that sees FCL and CGAL.
file(GLOB CFPLAN_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_geometry STATIC ${CFPLAN_GEOMETRY_SOURCES})
add_library(cfplan::geometry ALIAS cfplan_geometry)
target_link_libraries(cfplan_geometry PUBLIC cfplan_core PRIVATE fcl CGAL::CGAL cfplan_warnings)
