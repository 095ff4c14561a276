# spmtwin::io: the files users write and read (geometry YAML, CSV tables), with errors
# that name file, line and field.
add_library(spmtwin_io
  input_error.cc
  yaml_fields.cc
  geometry_file.cc
  csv_table.cc
  hand_csv.cc
  scenario_file.cc
  montecarlo_csv.cc
  output_file.cc
  output_folder.cc
  stop_request.cc
  utf8.cc
  thresholds_file.cc
  as_built_file.cc
  sweep_file.cc
  sweep_csv.cc
)
add_library(spmtwin::io ALIAS spmtwin_io)
target_link_libraries(spmtwin_io PUBLIC spmtwin::kin yaml-cpp fmt::fmt PRIVATE spmtwin_warnings)
