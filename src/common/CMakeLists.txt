add_library(pinnpc_common STATIC
  rotation.cpp
  error.cpp
  yaml_util.cpp
  range.cpp
  shard.cpp
  file_util.cpp
  interrupt.cpp
  progress.cpp
  text.cpp
)
target_include_directories(pinnpc_common PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pinnpc_common PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
