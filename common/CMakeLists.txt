# common: the error type with a location, the seeded RNG, the logger, atomic files, trajectories,
# the CSV line splitter of train.csv / eval.csv, the shared text helpers (did-you-mean, numbers,
# durations), the progress line of long commands and SIGINT/SIGTERM as a request to stop.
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
)
target_include_directories(brhpo_common PUBLIC ${PROJECT_SOURCE_DIR})
brhpo_target_defaults(brhpo_common)
target_link_libraries(brhpo_common PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
