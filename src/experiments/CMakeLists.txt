add_library(pinnpc_experiments STATIC scenario.cpp metrics.cpp loop.cpp runner.cpp controller_registry.cpp controller_factory.cpp identify.cpp
            force_dither.cpp)
# pinnpc reproduce: campaign files, the runs as child processes, the summary and claims (docs/reproduce.md).
target_sources(pinnpc_experiments PRIVATE campaign.cpp campaign_runs.cpp campaign_summary.cpp campaign_statistics.cpp process.cpp reproduce.cpp)
# pinnpc trials: seeded randomized campaigns on the same runs (docs/trials.md).
target_sources(pinnpc_experiments PRIVATE trials.cpp)
target_link_libraries(pinnpc_experiments PUBLIC pinnpc_common pinnpc_sim pinnpc_control pinnpc_mpc pinnpc_locomotion pinnpc_ident pinnpc_dynamics)
# pinnpc adopt: a new robot measured, calibrated, learned, tuned and evaluated (docs/adopt.md).
target_sources(pinnpc_experiments PRIVATE adopt.cpp adopt_cases.cpp adopt_tune.cpp adopt_survey.cpp adopt_data.cpp
                                          adopt_evaluate.cpp adopt_report.cpp)
# The training dataset generator (docs/data.md).
target_sources(pinnpc_experiments PRIVATE datagen_config.cpp datagen_draw.cpp datagen_episode.cpp datagen_pool.cpp
                                          datagen_merge.cpp datagen_check.cpp)
target_link_libraries(pinnpc_experiments PUBLIC pinnpc_pinn)
# A new robot measured and its estimator calibrated (pinnpc adopt's first steps; docs/robots.md).
target_sources(pinnpc_experiments PRIVATE robot_survey.cpp robot_survey_calibration.cpp)
