# pinnpc adopt: a new robot measured (robot_survey), calibrated, learned, tuned and evaluated (docs/adopt.md).
add_library(pinnpc_adopt STATIC adopt.cpp cases.cpp tune.cpp survey.cpp data.cpp evaluate.cpp report.cpp
                                robot_survey.cpp robot_survey_calibration.cpp)
target_link_libraries(pinnpc_adopt PUBLIC pinnpc_campaigns pinnpc_datagen pinnpc_scenario)
