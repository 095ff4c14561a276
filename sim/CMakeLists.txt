# The twin in MuJoCo 2.2.2, in layers (README, "Layout"):
#   sim/mjcf        spmtwin::mjcf         model text generation (no MuJoCo)
#   sim/            spmtwin::sim          runtime: model loading, control loop, controller API, bindings
#   sim/controllers spmtwin::controllers  the built-in controllers
#   sim/runner      spmtwin::runner       scenario runner, recorders, controller registry (dlopen)
add_subdirectory(mjcf)

add_library(spmtwin_sim
  mujoco_model.cc
  control_loop.cc
  master_binding.cc
  slave_binding.cc
  slave_forces.cc
  master_statics.cc
  sensor_stage.cc
)
add_library(spmtwin::sim ALIAS spmtwin_sim)
target_link_libraries(spmtwin_sim PUBLIC spmtwin::kin spmtwin::mjcf mujoco::mujoco PRIVATE fmt::fmt spmtwin_warnings)

add_subdirectory(controllers)
add_subdirectory(runner)
