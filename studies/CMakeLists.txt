# spmtwin::studies: studies over many runs (Monte Carlo over seeds, with shards and merge).
add_library(spmtwin_studies
  monte_carlo.cc
  sweep.cc
)
add_library(spmtwin::studies ALIAS spmtwin_studies)
target_link_libraries(spmtwin_studies PUBLIC spmtwin::runner spmtwin::io PRIVATE fmt::fmt nlohmann_json::nlohmann_json spmtwin_warnings)
