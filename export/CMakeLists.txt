# cfplan_export: firmware poly4d / compressed tables, CSV, JSON, C header; readers too.
file(GLOB CFPLAN_EXPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfplan_export STATIC ${CFPLAN_EXPORT_SOURCES})
add_library(cfplan::export ALIAS cfplan_export)
target_link_libraries(cfplan_export PUBLIC cfplan_core PRIVATE nlohmann_json::nlohmann_json cfplan_warnings)
