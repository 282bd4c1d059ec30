cmake_minimum_required(VERSION 3.22)
project(cfplan VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks for something else.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CFPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CFPLAN_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(CFPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CFPLAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Every dependency of the design card, found once here and linked PRIVATE by the
# one folder that wraps it.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt>=3.11)

# Warnings (and sanitizers) travel with this unexported interface target.
add_library(cfplan_warnings INTERFACE)
target_compile_options(cfplan_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(CFPLAN_WARNINGS_AS_ERRORS)
  target_compile_options(cfplan_warnings INTERFACE -Werror)
endif()
if(CFPLAN_SANITIZE)
  target_compile_options(cfplan_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(cfplan_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(solvers)
add_subdirectory(export)
add_subdirectory(sim)
add_subdirectory(cli)

if(CFPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CFPLAN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
