pinnpc_add_test(test_experiments SOURCES test_scenario.cpp test_controller_factory.cpp test_controller_registry.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_force_dither SOURCES test_force_dither.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_datagen_dither SOURCES test_datagen_dither.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_datagen_commands SOURCES test_datagen_commands.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_robot_survey SOURCES test_robot_survey.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_campaign SOURCES test_campaign.cpp test_campaign_statistics.cpp test_trials.cpp test_case_sets.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_metrics SOURCES test_metrics.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_adopt SOURCES test_adopt.cpp LIBS pinnpc_experiments)
# The controllers on shipped scenarios through the runner: cmpc's trot and gaits, every gait of
# the other controllers, the shipped robots, the identifying controllers' and l1-mpc's scenario runs.
pinnpc_add_test(test_scenario_runs SOURCES test_cmpc_trot.cpp test_cmpc_gaits.cpp test_robots.cpp test_controller_scenarios.cpp
                LIBS pinnpc_experiments)
# datagen end to end, and the shipped default model on a fresh trot with a payload outside its draws.
pinnpc_add_test(test_dataset_generate SOURCES test_dataset_generate.cpp LIBS pinnpc_experiments)
pinnpc_add_test(test_pinn_default SOURCES test_default_model.cpp LIBS pinnpc_experiments)
# The MPC's QPs of closed-loop runs (--record-qps): exact replay, the condensed backend's optimum.
pinnpc_add_test(test_qp_log_replay SOURCES test_qp_log_replay.cpp LIBS pinnpc_experiments)
