# The Python module `cfplan` (pybind11): build/python/cfplan*.so, importable with
# PYTHONPATH=build/python. It links the library targets (and cfplan_app for the mission
# reader and the simulation figures); nothing outside python/ sees pybind11.
file(GLOB CFPLAN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (its serial LTRANS note is a link warning, and it
# doubled the link time); the static libraries are not LTO objects anyway.
pybind11_add_module(cfplan_python MODULE NO_EXTRAS ${CFPLAN_PYTHON_SOURCES})
set_target_properties(cfplan_python PROPERTIES
  OUTPUT_NAME cfplan
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(cfplan_python PRIVATE cfplan_app nlohmann_json::nlohmann_json cfplan_warnings)
# The type stubs beside the module, for editors and type checkers.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cfplan.pyi ${PROJECT_BINARY_DIR}/python/cfplan.pyi COPYONLY)

# `cmake --install build --prefix P` puts the module in P's site-packages
# (P/lib/python3.X/site-packages; Debian's /usr/local/lib/python3/dist-packages is another
# choice: -DCFPLAN_PYTHON_INSTALL_DIR=...).
set(CFPLAN_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS cfplan_python LIBRARY DESTINATION ${CFPLAN_PYTHON_INSTALL_DIR})
# The modules Ipopt and FCL live in (core/module.hpp): beside the module, where it looks.
install(TARGETS cfplan_ipopt cfplan_fcl LIBRARY DESTINATION ${CFPLAN_PYTHON_INSTALL_DIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/cfplan.pyi DESTINATION ${CFPLAN_PYTHON_INSTALL_DIR})
