# An example controller plugin, built as its own project against spmtwin's public headers,
# either from an installed spmtwin (find_package):
#   cmake -S examples/joint_damping -B build/examples/joint_damping -DCMAKE_PREFIX_PATH=<prefix>
# or from a source tree:
#   cmake -S examples/joint_damping -B build/examples/joint_damping -DSPMTWIN_SOURCE_DIR=$PWD
#   cmake --build build/examples/joint_damping
# gives libspmtwin_joint_damping.so, which a scenario lists under `controllers:` as
# `plugin: <path>` (see joint_damping.yaml). The plugin links only MuJoCo: every call into
# spmtwin goes through the interfaces of sim/controller.h.
cmake_minimum_required(VERSION 3.22)
project(spmtwin_joint_damping LANGUAGES CXX)

# No CMAKE_CXX_STANDARD: spmtwin::plugin_api carries C++20 (target_compile_features), and so
# does the from-source stand-in below.
set(SPMTWIN_SOURCE_DIR "" CACHE PATH "An spmtwin source tree to build against (empty: find_package(spmtwin))")
if(SPMTWIN_SOURCE_DIR)
  if(NOT EXISTS "${SPMTWIN_SOURCE_DIR}/sim/controller.h")
    message(FATAL_ERROR "SPMTWIN_SOURCE_DIR=${SPMTWIN_SOURCE_DIR} has no sim/controller.h")
  endif()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(mujoco REQUIRED)
  add_library(spmtwin_plugin_api_from_source INTERFACE)
  target_include_directories(spmtwin_plugin_api_from_source INTERFACE ${SPMTWIN_SOURCE_DIR})
  target_link_libraries(spmtwin_plugin_api_from_source INTERFACE Eigen3::Eigen mujoco::mujoco)
  target_compile_features(spmtwin_plugin_api_from_source INTERFACE cxx_std_20)
  set(plugin_api spmtwin_plugin_api_from_source)
else()
  find_package(spmtwin 0.1 REQUIRED)
  set(plugin_api spmtwin::plugin_api)
endif()

add_library(spmtwin_joint_damping MODULE joint_damping.cc)
target_link_libraries(spmtwin_joint_damping PRIVATE ${plugin_api})
# Only the table entry is exported.
set_target_properties(spmtwin_joint_damping PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(spmtwin_joint_damping PRIVATE -Wall -Wextra -Wpedantic)
