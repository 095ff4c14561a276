# Headless GoogleTest suite, run through ctest.
add_library(spmtwin_test_support STATIC test_support.cc)
target_link_libraries(spmtwin_test_support PUBLIC spmtwin::kin GTest::gtest PRIVATE spmtwin_warnings)
target_compile_definitions(spmtwin_test_support PUBLIC
  SPMTWIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SPMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Extra compile options for the test executables' own sources only (the libraries they test
# keep the build's flags; header-only parts a test includes, e.g. the delay line, compile
# with the test): scripts/sanitize.sh gives -O0, the instrumented test sources compiling in
# about 60 % of the time. Space-separated, e.g. "-O0 -g0".
set(SPMTWIN_TEST_CXX_FLAGS "" CACHE STRING "Extra compile options for the test sources")
separate_arguments(spmtwin_test_cxx_flags UNIX_COMMAND "${SPMTWIN_TEST_CXX_FLAGS}")

# spmtwin_add_test(NAME source... [LIBS lib...]): one gtest executable, its tests discovered.
function(spmtwin_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_compile_options(${name} PRIVATE ${spmtwin_test_cxx_flags})
  target_link_libraries(${name} PRIVATE spmtwin_test_support GTest::gtest_main ${ARG_LIBS}
                                        spmtwin_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The kinematics' own tests: they link spmtwin::kin alone (Eigen), so they are built and run
# with SPMTWIN_WITH_MUJOCO=OFF too.
spmtwin_add_test(rotation_test rotation_test.cc)
spmtwin_add_test(fast_trig_test fast_trig_test.cc)
spmtwin_add_test(polynomial_roots_test polynomial_roots_test.cc)
spmtwin_add_test(master_geometry_test master_geometry_test.cc)
spmtwin_add_test(master_ikm_test master_ikm_test.cc)
spmtwin_add_test(master_jacobian_test master_jacobian_test.cc)
spmtwin_add_test(reference_vectors_test reference_vectors_test.cc)
spmtwin_add_test(fkm_round_trip_test fkm_round_trip_test.cc)
spmtwin_add_test(fkm_solver_test fkm_solver_test.cc)
spmtwin_add_test(fused_fkm_test fused_fkm_test.cc)
spmtwin_add_test(identification_test identification_test.cc)
spmtwin_add_test(calibration_prior_test calibration_prior_test.cc)
spmtwin_add_test(operator_impedance_test operator_impedance_test.cc)
spmtwin_add_test(joint_correction_test joint_correction_test.cc)
spmtwin_add_test(classic_fkm_test classic_fkm_test.cc)
spmtwin_add_test(improved_fkm_test improved_fkm_test.cc)
spmtwin_add_test(serial_fkm_test serial_fkm_test.cc)
spmtwin_add_test(slave_kinematics_test slave_kinematics_test.cc)
spmtwin_add_test(teleop_mapping_test teleop_mapping_test.cc)
spmtwin_add_test(statistics_test statistics_test.cc)
spmtwin_add_test(hold_steadiness_test hold_steadiness_test.cc)
spmtwin_add_test(engagement_test engagement_test.cc)
spmtwin_add_test(teleop_filters_test teleop_filters_test.cc)
spmtwin_add_test(teleop_master_side_test teleop_master_side_test.cc)
spmtwin_add_test(wave_slave_end_test wave_slave_end_test.cc)
spmtwin_add_test(teleop_stats_test teleop_stats_test.cc)
spmtwin_add_test(sensor_model_test sensor_model_test.cc)
spmtwin_add_test(hand_trajectory_test hand_trajectory_test.cc)

# The layers of README's "Layout": a lower layer never includes a higher one.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_check_catches_a_violation COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --self-test)
# README's "Layout" table names every folder of the tree, and no other.
add_test(NAME layout_table COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layout_table.py ${PROJECT_SOURCE_DIR})
add_test(NAME layout_table_check_catches_a_missing_row COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layout_table.py --self-test)
# No function over 80 lines (scripts/check_function_length.py, with its allow-list
# scripts/function_length_allow.txt), and the check's self-test (81 lines fail, 80 pass).
add_test(NAME function_length COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py ${PROJECT_SOURCE_DIR})
add_test(NAME function_length_self_test COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py --self-test)
# Every .h/.cc of the repository as clang-format-14 writes it (scripts/check_format.sh), and the
# check's self-test (a misformatted copy fails); skipped (exit 77) when clang-format is absent.
add_test(NAME formatting COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME formatting_self_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh --self-test)
set_tests_properties(formatting formatting_self_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The rest needs the twin (MuJoCo, io/, the program).
if(NOT SPMTWIN_WITH_MUJOCO)
  return()
endif()

spmtwin_add_test(mujoco_tools_test mujoco_tools_test.cc)
spmtwin_add_test(geometry_file_test geometry_file_test.cc LIBS spmtwin::io)
spmtwin_add_test(csv_table_test csv_table_test.cc LIBS spmtwin::io)
spmtwin_add_test(yaml_fields_test yaml_fields_test.cc LIBS spmtwin::io)
spmtwin_add_test(yaml_key_path_test yaml_key_path_test.cc LIBS spmtwin::io)
spmtwin_add_test(cli_test cli_test.cc LIBS spmtwin::io nlohmann_json::nlohmann_json)
spmtwin_add_test(outputs_test outputs_test.cc LIBS spmtwin::io nlohmann_json::nlohmann_json)
target_compile_definitions(outputs_test PRIVATE SPMTWIN_CLI_PATH="$<TARGET_FILE:spmtwin>")
add_dependencies(outputs_test spmtwin)
spmtwin_add_test(video_test video_test.cc LIBS spmtwin::io nlohmann_json::nlohmann_json)
spmtwin_add_test(calibrate_cli_test calibrate_cli_test.cc LIBS spmtwin::io)
target_compile_definitions(calibrate_cli_test PRIVATE SPMTWIN_CLI_PATH="$<TARGET_FILE:spmtwin>")
add_dependencies(calibrate_cli_test spmtwin)
target_compile_definitions(video_test PRIVATE SPMTWIN_CLI_PATH="$<TARGET_FILE:spmtwin>")
add_dependencies(video_test spmtwin)
target_compile_definitions(cli_test PRIVATE SPMTWIN_CLI_PATH="$<TARGET_FILE:spmtwin>")
add_dependencies(cli_test spmtwin)
spmtwin_add_test(master_mjcf_test master_mjcf_test.cc LIBS spmtwin::sim spmtwin::io)
spmtwin_add_test(control_loop_test control_loop_test.cc LIBS spmtwin::sim)
spmtwin_add_test(scenario_test scenario_test.cc LIBS spmtwin::runner)
spmtwin_add_test(model_cache_test model_cache_test.cc LIBS spmtwin::runner)
spmtwin_add_test(model_size_test model_size_test.cc LIBS spmtwin::runner)
spmtwin_add_test(render_test render_test.cc LIBS spmtwin::sim spmtwin::render)
spmtwin_add_test(number_text_test number_text_test.cc LIBS spmtwin::io)
spmtwin_add_test(slave_mjcf_test slave_mjcf_test.cc LIBS spmtwin::sim)
spmtwin_add_test(slave_forces_test slave_forces_test.cc LIBS spmtwin::sim)
spmtwin_add_test(master_statics_test master_statics_test.cc LIBS spmtwin::sim)
spmtwin_add_test(haptics_test haptics_test.cc LIBS spmtwin::runner)
spmtwin_add_test(teleop_controller_test teleop_controller_test.cc LIBS spmtwin::runner)
spmtwin_add_test(as_built_test as_built_test.cc LIBS spmtwin::sim spmtwin::io)
spmtwin_add_test(device_file_test device_file_test.cc LIBS spmtwin::runner)
spmtwin_add_test(paper_experiments_test paper_experiments_test.cc LIBS spmtwin::studies)
spmtwin_add_test(sweep_test sweep_test.cc LIBS spmtwin::studies nlohmann_json::nlohmann_json)

# The accuracy regression (issue 5): figures of a seeded noisy scenario against the
# checked-in thresholds; fails when any method gets less accurate.
add_test(NAME accuracy_regression
         COMMAND spmtwin check ${PROJECT_SOURCE_DIR}/sim/scenarios/regression.yaml
                 --thresholds ${PROJECT_SOURCE_DIR}/tests/data/accuracy_thresholds.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/accuracy_regression --overwrite)

# spmtwin_add_python_check(NAME SCRIPT TIMEOUT_S): tests/SCRIPT run by Debian's python3 on the
# spmtwin binary (its one argument), the test failing with the script's exit.
function(spmtwin_add_python_check name script timeout_s)
  add_test(NAME ${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:spmtwin>)
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout_s})
endfunction()

# The paper_device preset reproduces Table 2 (issue 10): the checked-in scenario is the fit's
# output, and its 20-seed Monte Carlo is within 15 % of the paper's six figures (~10 s).
spmtwin_add_python_check(paper_table2_reproduction paper_device_check.py 600)
# scripts/fit_one_paper_device.py's whole chain, run small (issue 23, item 3): exit 0/1 as its
# held-out verdict says, in- and out-of-sample losses, no held-out trial in the fit (~15 s).
spmtwin_add_python_check(one_device_fit one_device_fit_check.py 300)
# scripts/paper_population.py's chain, run small (issue 23, item 2): the figures, the paper's
# percentiles, the ordering's probability, a source removed, bad widths refused (~10 s).
spmtwin_add_python_check(paper_population paper_population_check.py 300)
# The fused covariance's NEES on the paper device after each calibration, over 30 held-out
# devices, in [2, 4.5]; with the noise alone far above (issue 23, item 5; ~30 s).
spmtwin_add_python_check(fused_nees fused_nees_check.py 900)
# scripts/verdict_over_operators.py on a two-run sweep (issue 24): a cell is stable only for
# every operator; bad sweeps refused (~3 s).
spmtwin_add_python_check(verdict_over_operators verdict_over_operators_check.py 300)

# Sweeps beyond one machine (issue 14): the Slurm scripts on a one-node cluster brought up
# for the test, and the README's GNU parallel commands; each merged result must equal the
# unsharded one, bit for bit.
add_test(NAME slurm_one_node COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_one_node.sh $<TARGET_FILE:spmtwin>)
set_tests_properties(slurm_one_node PROPERTIES TIMEOUT 420 RUN_SERIAL TRUE)
add_test(NAME slurm_without_cgroups
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_without_cgroups.sh $<TARGET_FILE:spmtwin>)
set_tests_properties(slurm_without_cgroups PROPERTIES TIMEOUT 420 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
add_test(NAME gnu_parallel COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gnu_parallel.sh $<TARGET_FILE:spmtwin>)
set_tests_properties(gnu_parallel PROPERTIES TIMEOUT 300)

# Controller plugins. The example (examples/joint_damping) is built as a project of its own,
# against the headers only, as a user would build theirs; the faulty ones come from one file.
set(SPMTWIN_EXAMPLE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/examples/joint_damping)
add_test(NAME example_plugin_build
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}/examples/joint_damping
                 -DBINARY=${SPMTWIN_EXAMPLE_PLUGIN_DIR} -DSPMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_project.cmake)
set_tests_properties(example_plugin_build PROPERTIES FIXTURES_SETUP example_plugin TIMEOUT 300)
foreach(mode NO_SYMBOL WRONG_ABI THROWS_AT_BUILD THROWS_AT_TICK MARKS_ITS_LOADING)
  string(TOLOWER ${mode} name)
  add_library(test_plugin_${name} MODULE plugins/test_plugin.cc)
  target_compile_definitions(test_plugin_${name} PRIVATE TEST_PLUGIN_MODE=MODE_${mode})
  target_link_libraries(test_plugin_${name} PRIVATE spmtwin::kin mujoco::mujoco)
  set_target_properties(test_plugin_${name} PROPERTIES CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  list(APPEND test_plugins test_plugin_${name})
endforeach()
add_executable(controller_plugin_test controller_plugin_test.cc)
target_link_libraries(controller_plugin_test PRIVATE spmtwin_test_support GTest::gtest_main spmtwin::runner spmtwin_warnings)
target_compile_definitions(controller_plugin_test PRIVATE
  SPMTWIN_EXAMPLE_PLUGIN="${SPMTWIN_EXAMPLE_PLUGIN_DIR}/libspmtwin_joint_damping.so"
  SPMTWIN_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins"
  SPMTWIN_CLI_PATH="$<TARGET_FILE:spmtwin>")
add_dependencies(controller_plugin_test spmtwin ${test_plugins})
gtest_discover_tests(controller_plugin_test DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED example_plugin)


# The hostile-input corpus (tests/data/hostile/cases.json), replayed against the program.
add_test(NAME hostile_inputs COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs.py
                                     $<TARGET_FILE:spmtwin>)
set_tests_properties(hostile_inputs PROPERTIES TIMEOUT 900)
# The bounded fuzz pass over every file reader (a few hundred seeded inputs).
add_executable(fuzz_readers fuzz_readers.cc)
target_link_libraries(fuzz_readers PRIVATE spmtwin::studies spmtwin::runner spmtwin::io spmtwin_warnings)
target_compile_definitions(fuzz_readers PRIVATE SPMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FUZZ_FINDINGS_DIR="${CMAKE_CURRENT_BINARY_DIR}/fuzz_findings")
add_test(NAME fuzz_readers COMMAND fuzz_readers 2026 60)
set_tests_properties(fuzz_readers PROPERTIES TIMEOUT 300)

# The CMake package: install, an external consumer, a plugin against the install, and the
# kinematics alone without MuJoCo (tests/install_tree.sh).
add_test(NAME install_tree COMMAND ${PROJECT_SOURCE_DIR}/tests/install_tree.sh ${CMAKE_BINARY_DIR} ${CMAKE_GENERATOR})
set_tests_properties(install_tree PROPERTIES TIMEOUT 600)

# Every ```sh block of README.md and docs/*.md, as written, in a fresh copy of the tracked files
# with this build's programs (tests/readme_commands.sh; ~2 min on 2 cores).
add_test(NAME readme_commands
         COMMAND ${PROJECT_SOURCE_DIR}/tests/readme_commands.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(readme_commands PROPERTIES TIMEOUT 900)

# The Python module's tests (pytest), when it is built.
if(TARGET spmtwin_python)
  add_test(NAME python_tests COMMAND Python3::Interpreter -m pytest -q -p no:cacheprovider
                                     ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:spmtwin_python>;SPMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SPMTWIN_CLI=$<TARGET_FILE:spmtwin>"
    TIMEOUT 300)
  # The Python controller example runs the default scenario to its end with status ok.
  add_test(NAME python_example COMMAND Python3::Interpreter
                                       ${PROJECT_SOURCE_DIR}/examples/python/joint_damping.py
                                       ${PROJECT_SOURCE_DIR}/sim/scenarios/default.yaml)
  set_tests_properties(python_example PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:spmtwin_python>" PASS_REGULAR_EXPRESSION "^ok after 9.999 s"
    TIMEOUT 120)
endif()
