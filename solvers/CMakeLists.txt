# cfplan_solvers: TSP, min-snap, time allocation. The only place that sees Ipopt and NLopt.
file(GLOB CFPLAN_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_solvers STATIC ${CFPLAN_SOLVERS_SOURCES})
add_library(cfplan::solvers ALIAS cfplan_solvers)
target_link_libraries(cfplan_solvers PUBLIC cfplan_core PRIVATE PkgConfig::IPOPT NLopt::nlopt Threads::Threads cfplan_warnings)
