# spmtwin::io: the files users write and read (geometry YAML, CSV tables), with errors
# that name file, line and field.
add_library(spmtwin_io
  input_error.cc
  input_file.cc
  number_text.cc
  yaml_fields.cc
  geometry_file.cc
  csv_table.cc
  hand_csv.cc
  scenario_file.cc
  scenario_hand.cc
  scenario_sensors.cc
  scenario_device.cc
  scenario_output.cc
  scenario_controllers.cc
  yaml_key_path.cc
  montecarlo_csv.cc
  output_file.cc
  output_folder.cc
  stop_request.cc
  utf8.cc
  thresholds_file.cc
  as_built_file.cc
  device_file.cc
  sweep_file.cc
  sweep_csv.cc
  build_info.cc
  video_encoder.cc
  identified_file.cc
  ${CMAKE_CURRENT_BINARY_DIR}/build_info_generated.cc
)
add_library(spmtwin::io ALIAS spmtwin_io)
# The version, commit and compiler, written at every build (rewritten only when they change).
add_custom_target(spmtwin_build_info
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_info_generated.cc
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_info_generated.cc -DVERSION=${PROJECT_VERSION}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
  COMMENT "spmtwin build info (version, commit, compiler)")
add_dependencies(spmtwin_io spmtwin_build_info)
target_link_libraries(spmtwin_io PUBLIC spmtwin::kin yaml-cpp fmt::fmt PRIVATE spmtwin_warnings)
