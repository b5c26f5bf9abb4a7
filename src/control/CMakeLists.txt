add_library(pinnpc_control STATIC stand_controller.cpp cmpc_controller.cpp convex_mpc_trot.cpp
  opi_stand_controller.cpp locomotion_assembly.cpp identifying_force_qp_controller.cpp acql_controller.cpp mpc_horizon.cpp opi_pinnpc_controller.cpp pose_pid.cpp payload.cpp
  identify_then_trot.cpp identify_only_controller.cpp force_qp_trot.cpp l1_adaptation.cpp l1_mpc_controller.cpp robot_scale.cpp stance_force_qp.cpp
  tuned_defaults.cpp)
target_link_libraries(pinnpc_control PUBLIC pinnpc_common pinnpc_mpc pinnpc_locomotion pinnpc_ident pinnpc_qp)
