# libFuzzer targets for every reader (scripts/fuzz builds and runs them, -DCFPLAN_FUZZ=ON,
# clang). They link only what the readers need: core, export, the mesh parser and the
# mission reader; not CGAL, FCL or the solvers, whose instrumented build under clang would
# cost CI more than the fuzzing itself.
add_library(cfplan_fuzz_mesh_parse STATIC ${PROJECT_SOURCE_DIR}/geometry/mesh_parse.cpp)
target_link_libraries(cfplan_fuzz_mesh_parse PUBLIC cfplan_core PRIVATE cfplan_warnings)

add_library(cfplan_fuzz_mission STATIC ${PROJECT_SOURCE_DIR}/cli/mission_reader.cpp mesh_stub.cpp)
target_link_libraries(cfplan_fuzz_mission PUBLIC cfplan_core cfplan_fuzz_mesh_parse PRIVATE yaml-cpp cfplan_warnings)

add_custom_target(cfplan_fuzz_all)
function(cfplan_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} cfplan_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(cfplan_fuzz_all fuzz_${name})
endfunction()

foreach(format poly4d compressed csv json)
  cfplan_fuzz_target(${format} fuzz_trajectory.cpp cfplan_export)
  target_compile_definitions(fuzz_${format} PRIVATE CFPLAN_FUZZ_FORMAT=${format})
endforeach()
foreach(format stl obj off ply)
  cfplan_fuzz_target(${format} fuzz_mesh.cpp cfplan_fuzz_mesh_parse)
  target_compile_definitions(fuzz_${format} PRIVATE CFPLAN_FUZZ_EXTENSION=".${format}")
endforeach()
cfplan_fuzz_target(mission fuzz_mission.cpp cfplan_fuzz_mission)
cfplan_fuzz_target(manifest fuzz_manifest.cpp cfplan_export)
target_compile_definitions(fuzz_manifest PRIVATE CFPLAN_FUZZ_BLOBS="${CMAKE_CURRENT_SOURCE_DIR}/manifest_blobs")
cfplan_fuzz_target(fleet fuzz_fleet.cpp cfplan_export)
target_compile_definitions(fuzz_fleet PRIVATE CFPLAN_FUZZ_BLOBS="${CMAKE_CURRENT_SOURCE_DIR}/manifest_blobs")
# The report's escaping: the HTML writer and the SVG with hostile strings (report/ links
# core and export only).
cfplan_fuzz_target(report fuzz_report.cpp cfplan_report)
cfplan_fuzz_target(timed_points fuzz_timed_points.cpp cfplan_export)
