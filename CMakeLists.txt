cmake_minimum_required(VERSION 3.22)
project(spmtwin VERSION 0.1.0 LANGUAGES CXX)

# A physics-simulated digital twin of a special spherical parallel master (Saafi et al. 2020)
# driving an RCM surgical slave. Layers: src/ (pure kinematics, Eigen only) <- io/ (files)
# <- sim/ (MuJoCo) <- apps/ (the spmtwin command line).

option(SPMTWIN_WITH_MUJOCO "Build the MuJoCo twin (sim/, render/, apps/); OFF builds and installs only the kinematics (src/, Eigen only)" ON)
option(SPMTWIN_BUILD_TESTS "Build the GoogleTest suite (with SPMTWIN_WITH_MUJOCO=OFF: the tests of the kinematics alone and the source checks)" ON)
option(SPMTWIN_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(SPMTWIN_BUILD_PYTHON "Build the Python module (python/, needs pybind11)" ON)
option(SPMTWIN_WERROR "Treat warnings in spmtwin's own code as errors (CI)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian's Python (with numpy, matplotlib, pytest, pybind11 from scripts/setup.sh), not a
# pyenv or venv interpreter earlier on PATH; -DPython3_EXECUTABLE=... overrides it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter (Debian's)")
endif()
if(SPMTWIN_WITH_MUJOCO)
  find_package(yaml-cpp REQUIRED)
  find_package(fmt REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(mujoco REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
endif()

# Warnings for our own targets only.
add_library(spmtwin_warnings INTERFACE)
target_compile_options(spmtwin_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
if(SPMTWIN_WERROR)
  target_compile_options(spmtwin_warnings INTERFACE -Werror)
endif()

add_subdirectory(src)
if(SPMTWIN_WITH_MUJOCO)
  add_subdirectory(io)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(studies)
  add_subdirectory(apps)
  if(SPMTWIN_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

# cmake --install: libraries, headers, the program, the models, spmtwinConfig.cmake.
include(cmake/install.cmake)

if(SPMTWIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(SPMTWIN_BUILD_BENCH AND SPMTWIN_WITH_MUJOCO)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
