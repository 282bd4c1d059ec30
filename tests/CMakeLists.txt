find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per folder under test; sources are globbed so that a new
# test file needs no CMake edit.
function(cfplan_add_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target cfplan_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads cfplan_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    CFPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CFPLAN_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    CFPLAN_BINARY="$<TARGET_FILE:cfplan>")
  add_dependencies(${target} cfplan)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

cfplan_add_test_folder(core cfplan_core)
cfplan_add_test_folder(geometry cfplan_geometry)
cfplan_add_test_folder(solvers cfplan_solvers)
cfplan_add_test_folder(export cfplan_export)
cfplan_add_test_folder(cli cfplan_app)
cfplan_add_test_folder(report cfplan_report)

# The HTML reports opened in Debian's headless Chromium (skipped where it is missing).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME ReportInBrowser COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.py
           $<TARGET_FILE:cfplan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(ReportInBrowser PROPERTIES SKIP_RETURN_CODE 77 LABELS report TIMEOUT 600)
  # Every cfplan command in README.md's sh blocks, with the exit code the README gives it.
  add_test(NAME ReadmeExamples COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py
           $<TARGET_FILE:cfplan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(ReadmeExamples PROPERTIES LABELS readme TIMEOUT 300)
endif()
cfplan_add_test_folder(sim cfplan_sim cfplan_export)  # export only to read the test data
cfplan_add_test_folder(planner cfplan_planner)
cfplan_add_test_folder(fleet cfplan_fleet cfplan_export)  # export only to read the test data

# The Python module's pytest suite (python/tests), one ctest test per file, run by Debian's
# interpreter with PYTHONPATH at the built module. Without the module (no pybind11, or left
# out) one test reports the skip (exit 77) with the reason. pytest exits 5 when it collects nothing,
# which ctest counts as the failure it is.
file(GLOB CFPLAN_PYTEST_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
if(CFPLAN_PYTHON)
  foreach(file ${CFPLAN_PYTEST_FILES})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CFPLAN_BINARY=$<TARGET_FILE:cfplan>;CFPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};CFPLAN_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
else()
  add_test(NAME python.skipped
           COMMAND sh -c "echo 'python tests skipped: the Python module was not built: ${CFPLAN_PYTHON_WHY}'; exit 77")
  set_tests_properties(python.skipped PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
endif()
