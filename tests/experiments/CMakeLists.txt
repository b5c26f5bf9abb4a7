# Four executables (each one translation unit in the unity build; ctest runs every TEST in its own
# process either way). The scenario layer, the controller registry, datagen's parts, adopt's
# parts, metrics:
pinnpc_add_test(test_experiments
  SOURCES test_scenario.cpp test_controller_factory.cpp test_controller_registry.cpp test_force_dither.cpp
          test_datagen_dither.cpp test_robot_survey.cpp test_metrics.cpp test_adopt.cpp
  LIBS pinnpc_experiments)
# Campaigns, their statistics, trials, case sets:
pinnpc_add_test(test_campaign SOURCES test_campaign.cpp test_campaign_statistics.cpp test_trials.cpp test_case_sets.cpp
                LIBS pinnpc_experiments)
pinnpc_add_test(test_datagen_commands SOURCES test_datagen_commands.cpp LIBS pinnpc_experiments)
# Closed-loop runs through the runner: cmpc's trot and gaits, every gait of the other controllers,
# the shipped robots, the identifying controllers' and l1-mpc's scenario runs; datagen end to end
# and the shipped default model on a fresh trot with a payload outside its draws; the MPC's QPs of
# closed-loop runs (--record-qps): exact replay, the condensed backend's optimum.
pinnpc_add_test(test_experiments_runs
  SOURCES test_cmpc_trot.cpp test_cmpc_gaits.cpp test_robots.cpp test_controller_scenarios.cpp
          test_dataset_generate.cpp test_default_model.cpp test_qp_log_replay.cpp
  LIBS pinnpc_experiments)
