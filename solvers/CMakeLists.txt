# cfplan_solvers: TSP, min-snap, time allocation. The only place that sees Ipopt and NLopt.
# Ipopt (with MUMPS, LAPACK, BLAS, Fortran) lives in the module libcfplan_ipopt.so, loaded
# on the first Ipopt solve (core/module.hpp): commands that never solve never load it.
file(GLOB CFPLAN_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CFPLAN_SOLVERS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_backend.cpp)
add_library(cfplan_solvers STATIC ${CFPLAN_SOLVERS_SOURCES})
add_library(cfplan::solvers ALIAS cfplan_solvers)
target_link_libraries(cfplan_solvers PUBLIC cfplan_core PRIVATE NLopt::nlopt Threads::Threads cfplan_warnings)

add_library(cfplan_ipopt MODULE ipopt_backend.cpp)
target_include_directories(cfplan_ipopt PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cfplan_ipopt PRIVATE PkgConfig::IPOPT cfplan_warnings)
set_target_properties(cfplan_ipopt PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(cfplan_solvers cfplan_ipopt)
