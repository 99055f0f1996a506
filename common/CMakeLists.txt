# common: the error type with a location, the seeded RNG, the logger, atomic files, trajectories,
# the CSV line splitter of train.csv / eval.csv, the shared text helpers (did-you-mean, numbers,
# durations), the progress line of long commands, SIGINT/SIGTERM as a request to stop, and the
# located errors of YAML files (yaml_file.h: yaml-cpp, for the world and sweep loaders).
find_package(yaml-cpp REQUIRED)

add_library(brhpo_common STATIC
  atomic_file.cc
  check.cc
  csv.cc
  error.cc
  file_util.cc
  log.cc
  progress.cc
  rng.cc
  stop_signal.cc
  text.cc
  trajectory.cc
  yaml_file.cc
)
target_include_directories(brhpo_common PUBLIC ${PROJECT_SOURCE_DIR})
# yaml-cpp is private: only the loaders that include common/yaml_file.h see it (and link it).
target_include_directories(brhpo_common SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(brhpo_common
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
brhpo_target_defaults(brhpo_common)
