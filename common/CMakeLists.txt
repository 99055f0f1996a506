# common: the error type with a location, the seeded RNG, the logger. No dependencies.
add_library(brhpo_common STATIC
  error.cc
  log.cc
  rng.cc
)
target_include_directories(brhpo_common PUBLIC ${PROJECT_SOURCE_DIR})
brhpo_target_defaults(brhpo_common)
