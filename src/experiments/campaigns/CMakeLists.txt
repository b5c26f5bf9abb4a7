# pinnpc reproduce and pinnpc trials: campaign files, the runs as child processes, summaries,
# statistics over seeds (docs/reproduce.md, docs/trials.md); the named case sets.
#
# The case sets configs/cases/*.yaml are built into the binary (case_sets_data.cpp, generated):
# one definition for the campaigns, pinnpc adopt and scripts/cases.py, wherever the binary runs.
file(GLOB case_set_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/cases/*.yaml)
set(PINNPC_CASE_SETS "")
foreach(f ${case_set_files})
  get_filename_component(set_name ${f} NAME_WE)
  file(READ ${f} set_text)
  string(APPEND PINNPC_CASE_SETS "    {\"${set_name}\", R\"pinnpc_yaml(${set_text})pinnpc_yaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
configure_file(case_sets_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/case_sets_data.cpp @ONLY)

add_library(pinnpc_campaigns STATIC campaign.cpp runs.cpp summary.cpp statistics.cpp process.cpp reproduce.cpp trials.cpp
                                    case_sets.cpp ${CMAKE_CURRENT_BINARY_DIR}/case_sets_data.cpp)
target_link_libraries(pinnpc_campaigns PUBLIC pinnpc_scenario pinnpc_datagen)
