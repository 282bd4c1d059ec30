# cfplan_geometry: the only place that sees FCL and CGAL. FCL lives in the module
# libcfplan_fcl.so (surface_distance_fcl.cpp), loaded with the first mesh (core/module.hpp).
file(GLOB CFPLAN_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CFPLAN_GEOMETRY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/surface_distance_fcl.cpp)
add_library(cfplan_geometry STATIC ${CFPLAN_GEOMETRY_SOURCES})
add_library(cfplan::geometry ALIAS cfplan_geometry)
target_link_libraries(cfplan_geometry PUBLIC cfplan_core PRIVATE CGAL::CGAL cfplan_warnings)

add_library(cfplan_fcl MODULE surface_distance_fcl.cpp)
target_include_directories(cfplan_fcl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cfplan_fcl PRIVATE fcl Eigen3::Eigen cfplan_warnings)
set_target_properties(cfplan_fcl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(cfplan_geometry cfplan_fcl)
