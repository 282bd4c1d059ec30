# cfplan_report: the self-contained HTML report and the static SVG picture. Debian's
# three.js (libjs-three) is embedded at build time, so a report loads nothing when viewed.
find_file(CFPLAN_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(NOT CFPLAN_THREE_JS)
  message(FATAL_ERROR "three.min.js not found: install Debian's libjs-three (scripts/setup.sh does)")
endif()
file(GLOB CFPLAN_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_report STATIC ${CFPLAN_REPORT_SOURCES})
add_library(cfplan::report ALIAS cfplan_report)
target_link_libraries(cfplan_report PUBLIC cfplan_core cfplan_export PRIVATE nlohmann_json::nlohmann_json cfplan_warnings)
target_compile_definitions(cfplan_report PRIVATE
  CFPLAN_THREE_JS_PATH="${CFPLAN_THREE_JS}"
  CFPLAN_REPORT_PAGE_JS_PATH="${CMAKE_CURRENT_SOURCE_DIR}/report_page.js")
# The assembler includes the files: rebuild when they change.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/embedded_js.cpp PROPERTIES
  OBJECT_DEPENDS "${CFPLAN_THREE_JS};${CMAKE_CURRENT_SOURCE_DIR}/report_page.js")
