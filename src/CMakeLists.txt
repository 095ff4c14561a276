# spmtwin::kin: the master's kinematics (geometry, IKM, Jacobian, the paper's three FKM
# methods). Pure math: links Eigen and nothing else.
add_library(spmtwin_kin
  math/rotation.cc
  math/polynomial_roots.cc
  math/spherical_rrr.cc
  master/master_geometry.cc
  master/as_built.cc
  master/master_ikm.cc
  master/master_jacobian.cc
  master/closure_equations.cc
  master/workspace.cc
  master/dexterity_map.cc
  fkm/fkm_result.cc
  fkm/serial_fkm.cc
  fkm/improved_fkm.cc
  fkm/classic_fkm.cc
  fkm/fused_fkm.cc
  fkm/fkm_solver.cc
  calibration/joint_correction.cc
  calibration/identification.cc
  calibration/bench_procedure.cc
  calibration/calibration_prior.cc
  slave/slave_kinematics.cc
  teleop/teleop_mapping.cc
  teleop/passivity.cc
  teleop/engagement.cc
  teleop/wave_slave_end.cc
  teleop/teleop_stats.cc
  teleop/hold_steadiness.cc
  teleop/operator_impedance.cc
  sensors/sensor_model.cc
  trajectory/hand_trajectory.cc
  trajectory/hand_reach.cc
)
add_library(spmtwin::kin ALIAS spmtwin_kin)
target_include_directories(spmtwin_kin PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:include/spmtwin>)
set_target_properties(spmtwin_kin PROPERTIES EXPORT_NAME kinematics)
add_library(spmtwin::kinematics ALIAS spmtwin_kin)
target_link_libraries(spmtwin_kin PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:spmtwin_warnings>)
# The headers use C++20 (std::span, std::numbers): a consumer gets it with the target.
target_compile_features(spmtwin_kin PUBLIC cxx_std_20)
# errno is never read: let sqrt compile to one instruction.
target_compile_options(spmtwin_kin PRIVATE -fno-math-errno)
