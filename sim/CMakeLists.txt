# cfplan_sim: closed-loop simulation of a Crazyflie flying a trajectory as the firmware
# would (rigid body, rotors, high-level commander, Mellinger and Lee). Depends on core only.
file(GLOB CFPLAN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_sim STATIC ${CFPLAN_SIM_SOURCES})
add_library(cfplan::sim ALIAS cfplan_sim)
target_link_libraries(cfplan_sim PUBLIC cfplan_core PRIVATE cfplan_warnings)
