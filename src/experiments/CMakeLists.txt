# The experiments layer, one library per product (docs/design.md):
#   scenario/   one run: the scenario file, the controller registry and factory, the loop, the
#               runner, the metrics, and `pinnpc identify`;
#   datagen/    the training dataset generator (docs/data.md);
#   campaigns/  `pinnpc reproduce` and `pinnpc trials` on one engine of child-process runs
#               (docs/reproduce.md, docs/trials.md);
#   adopt/      `pinnpc adopt`: a new robot measured, calibrated, learned, tuned and evaluated
#               (docs/adopt.md).
# Each depends only on those listed before it. pinnpc_experiments is all four.
add_subdirectory(scenario)
add_subdirectory(datagen)
add_subdirectory(campaigns)
add_subdirectory(adopt)
add_library(pinnpc_experiments INTERFACE)
target_link_libraries(pinnpc_experiments INTERFACE pinnpc_scenario pinnpc_datagen pinnpc_campaigns pinnpc_adopt)
