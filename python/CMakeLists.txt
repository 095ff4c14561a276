# python/: the `spmtwin` Python module (pybind11): the kinematics vectorised over numpy
# arrays and the twin's scenario runner. Built when pybind11 is found (scripts/setup.sh
# installs it); tests in python/tests (pytest), run by ctest as python_tests.
find_package(Python3 COMPONENTS Interpreter Development)
set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python3 found above
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "spmtwin: pybind11 not found, the Python module is not built")
  return()
endif()
# NO_EXTRAS: no LTO (one file; the libraries it links are built without it).
pybind11_add_module(spmtwin_python NO_EXTRAS spmtwin_module.cc)
set_target_properties(spmtwin_python PROPERTIES OUTPUT_NAME spmtwin
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(spmtwin_python PRIVATE spmtwin::runner spmtwin::io spmtwin::kin
                                             nlohmann_json::nlohmann_json)
