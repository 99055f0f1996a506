# worlds: world files (*.yaml) -> WorldSpec (yaml-cpp). Knows nothing of Bullet.
# The format is documented in worlds/README.md; the shipped worlds are the *.yaml files here.
find_package(yaml-cpp REQUIRED)

add_library(brhpo_worlds STATIC
  loader/world_geometry.cc
  loader/world_loader.cc
  loader/world_report.cc
)
target_include_directories(brhpo_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(brhpo_worlds SYSTEM PUBLIC ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(brhpo_worlds PUBLIC brhpo_common Eigen3::Eigen yaml-cpp)
# Where shipped worlds and robot models live in the source tree (WorldsDir(), SourceRoot()).
target_compile_definitions(brhpo_worlds PRIVATE
  BRHPO_WORLDS_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}"
  BRHPO_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
brhpo_target_defaults(brhpo_worlds)
