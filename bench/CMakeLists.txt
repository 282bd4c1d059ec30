# Google Benchmark programs: one executable per bench_*.cpp. Not tests: run them by hand
# (`build/bench/bench_<name>`) or through scripts/bench.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cfplan_app benchmark::benchmark cfplan_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/bench)  # tests/ and bench/ support
  target_compile_definitions(${name} PRIVATE CFPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CFPLAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endforeach()
