# Google Benchmark suite: `bench` runs the forward models on random workspace poses.
add_executable(fkm_benchmark fkm_benchmark.cc)
target_link_libraries(fkm_benchmark PRIVATE spmtwin::kin benchmark::benchmark spmtwin_warnings)
add_custom_target(bench
  COMMAND fkm_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
  DEPENDS fkm_benchmark
  COMMENT "Forward-model benchmarks (medians of 5 repetitions)"
  USES_TERMINAL)

# A driver for callgrind: repeatable instruction counts per call (scripts/instruction_counts.sh).
add_executable(fkm_instruction_count fkm_instruction_count.cc)
target_link_libraries(fkm_instruction_count PRIVATE spmtwin::kin spmtwin_warnings)

# Where a picture's cost goes, phase by phase (CPU time; scripts/render_profile.sh runs it
# under callgrind too).
add_executable(render_profile render_profile.cc)
target_link_libraries(render_profile PRIVATE spmtwin::runner spmtwin::sim fmt::fmt spmtwin_warnings)
target_include_directories(render_profile PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(render_profile spmtwin_render)

# One snapshot and one video frame per quality level (`render_benchmark`).
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark PRIVATE spmtwin::render spmtwin::sim benchmark::benchmark spmtwin_warnings)
target_compile_definitions(render_benchmark PRIVATE SPMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
