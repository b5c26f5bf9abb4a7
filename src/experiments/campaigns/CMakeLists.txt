# pinnpc reproduce and pinnpc trials: campaign files, the runs as child processes, summaries,
# statistics over seeds (docs/reproduce.md, docs/trials.md).
add_library(pinnpc_campaigns STATIC campaign.cpp runs.cpp summary.cpp statistics.cpp process.cpp reproduce.cpp trials.cpp)
target_link_libraries(pinnpc_campaigns PUBLIC pinnpc_scenario pinnpc_datagen)
