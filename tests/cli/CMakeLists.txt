# End-to-end checks of the pinnpc CLI (the binary is build/pinnpc).
add_test(NAME cli.sim_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.sim_bad_input PROPERTIES TIMEOUT 300)
# pinnpc controllers: the registry's listing (text, --json for scripts/cases.py) and bad names.
add_test(NAME cli.controllers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_controllers.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.controllers PROPERTIES TIMEOUT 120)
add_test(NAME cli.sim_stand_100kg COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_stand.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.sim_stand_100kg PROPERTIES TIMEOUT 120)
add_test(NAME cli.edges COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_edges.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.edges PROPERTIES TIMEOUT 300)
add_test(NAME cli.sim_video COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_video.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.sim_video PROPERTIES TIMEOUT 300)
# pinnpc reproduce --quick end to end (report, figures, metrics.json, video, rerun, errors), then its
# shards and merge against it (the fixture: the quick campaign's folder).
set(reproduce_quick_out ${CMAKE_BINARY_DIR}/test-reproduce-quick)
add_test(NAME cli.reproduce_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce.sh $<TARGET_FILE:pinnpc_cli>
         ${reproduce_quick_out} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.reproduce_quick PROPERTIES TIMEOUT 300 FIXTURES_SETUP reproduce_quick)
add_test(NAME cli.reproduce_shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce_shards.sh
         $<TARGET_FILE:pinnpc_cli> ${reproduce_quick_out} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.reproduce_shards PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED reproduce_quick)
# A table's campaign (report: false, each controller's trot_duration after its own trot start).
add_test(NAME cli.reproduce_table COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce_table.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.reproduce_table PROPERTIES TIMEOUT 120)
if(TARGET pinnpc_trainer)
  add_test(NAME cli.reproduce_retrain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce_retrain.sh
           $<TARGET_FILE:pinnpc_cli> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.reproduce_retrain PROPERTIES TIMEOUT 600)
endif()
# pinnpc trials: a tiny seeded campaign twice (the same CSV bytes), rerun, shards, bad configs.
add_test(NAME cli.trials COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_trials.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.trials PROPERTIES TIMEOUT 300)
# Issue 25's edges, one section per item (needs unshare -rm for the full-disk cases).
add_test(NAME cli.faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_faults.sh $<TARGET_FILE:pinnpc_cli>
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.faults PROPERTIES TIMEOUT 300)
# The seeded fuzzing harness (scripts/fuzz_cli.py, docs/testing.md "Fuzzing"): the CI seed set,
# 520 mutated inputs against the contract (about 90 s on 2 cores). `ctest -L fuzz`.
add_test(NAME fuzz.cli COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/fuzz_cli.py --pinnpc $<TARGET_FILE:pinnpc_cli>
         --seed 1 --count 520 --jobs 2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(fuzz.cli PROPERTIES TIMEOUT 900 LABELS fuzz COST 100)
# pinnpc adopt: input errors, and its first stages (survey, calibrate, bound) on a copy of the revolute robot.
if(TARGET pinnpc_trainer)
  add_test(NAME cli.adopt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_adopt.sh $<TARGET_FILE:pinnpc_cli>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # COST: a fresh build has no timing history; the longest test starts first so that it runs beside
  # the others, not after them.
  set_tests_properties(cli.adopt PROPERTIES TIMEOUT 1200 COST 300)
endif()
