# spmtwin::mjcf: the MJCF text of the robots, generated from the kinematics' own parameters
# (models/*.xml are its output). Links the kinematics and fmt; no MuJoCo.
add_library(spmtwin_mjcf
  mjcf_document.cc
  master_mjcf.cc
  slave_mjcf.cc
)
add_library(spmtwin::mjcf ALIAS spmtwin_mjcf)
target_link_libraries(spmtwin_mjcf PUBLIC spmtwin::kin PRIVATE fmt::fmt $<BUILD_INTERFACE:spmtwin_warnings>)
target_compile_features(spmtwin_mjcf PUBLIC cxx_std_20)
set_target_properties(spmtwin_mjcf PROPERTIES EXPORT_NAME mjcf)
