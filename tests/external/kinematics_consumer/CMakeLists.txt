# A project outside spmtwin that uses its installed kinematics (tests/install_tree.sh):
#   cmake -S tests/external/kinematics_consumer -B B -DCMAKE_PREFIX_PATH=<spmtwin prefix>
cmake_minimum_required(VERSION 3.22)
project(spmtwin_kinematics_consumer LANGUAGES CXX)
# No CMAKE_CXX_STANDARD on purpose: spmtwin::kinematics carries its C++20 requirement
# (target_compile_features), which is what this consumer proves.
find_package(spmtwin 0.1 REQUIRED)
add_executable(kinematics_consumer main.cc)
target_link_libraries(kinematics_consumer PRIVATE spmtwin::kinematics)
