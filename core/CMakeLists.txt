# cfplan_core: value types, polynomials, trajectories, vehicle, mission model. Eigen only.
file(GLOB CFPLAN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_core STATIC ${CFPLAN_CORE_SOURCES})
add_library(cfplan::core ALIAS cfplan_core)
target_include_directories(cfplan_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cfplan_core PUBLIC Eigen3::Eigen PRIVATE Threads::Threads cfplan_warnings)
target_compile_definitions(cfplan_core PUBLIC CFPLAN_VERSION="${PROJECT_VERSION}")
# The modules (core/module.hpp) are built into the top of the build tree.
target_link_libraries(cfplan_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(cfplan_core PRIVATE CFPLAN_MODULE_BUILD_DIR="${PROJECT_BINARY_DIR}")
