# The training dataset generator: config, draws, episodes, the worker pool, merge, checks (docs/data.md).
add_library(pinnpc_datagen STATIC config.cpp draw.cpp episode.cpp pool.cpp merge.cpp check.cpp force_dither.cpp)
target_link_libraries(pinnpc_datagen PUBLIC pinnpc_scenario pinnpc_pinn)
