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
  operator_hand.cc
  slave_binding.cc
  slave_forces.cc
  master_statics.cc
  sensor_stage.cc
)
add_library(spmtwin::sim ALIAS spmtwin_sim)
target_link_libraries(spmtwin_sim PUBLIC spmtwin::kin spmtwin::mjcf mujoco::mujoco PRIVATE fmt::fmt $<BUILD_INTERFACE:spmtwin_warnings>)
target_compile_features(spmtwin_sim PUBLIC cxx_std_20)
set_target_properties(spmtwin_sim PROPERTIES EXPORT_NAME sim)
# The controller API for plugins: headers only (sim/controller.h and what it includes), with
# Eigen and MuJoCo; a plugin links nothing of spmtwin.
add_library(spmtwin_plugin_api INTERFACE)
add_library(spmtwin::plugin_api ALIAS spmtwin_plugin_api)
target_include_directories(spmtwin_plugin_api INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                         $<INSTALL_INTERFACE:include/spmtwin>)
target_link_libraries(spmtwin_plugin_api INTERFACE Eigen3::Eigen mujoco::mujoco)
target_compile_features(spmtwin_plugin_api INTERFACE cxx_std_20)
set_target_properties(spmtwin_plugin_api PROPERTIES EXPORT_NAME plugin_api)

add_subdirectory(controllers)
add_subdirectory(runner)
