# The `brhpo` executable: argument parsing and wiring only.
set(BRHPO_APP_SOURCES
  main.cc
  cmd_bench.cc
  cmd_report.cc
  cmd_robot.cc
  cmd_sweep.cc
  cmd_train.cc
  cmd_world.cc
)
if(BRHPO_WITH_RENDER)
  list(APPEND BRHPO_APP_SOURCES cmd_plot.cc cmd_render.cc)
else()
  list(APPEND BRHPO_APP_SOURCES cmd_render_disabled.cc)
endif()
add_executable(brhpo ${BRHPO_APP_SOURCES})
target_compile_definitions(brhpo PRIVATE BRHPO_VERSION="${PROJECT_VERSION}")
target_link_libraries(brhpo PRIVATE
  brhpo_common brhpo_robots brhpo_worlds brhpo_physics brhpo_tasks brhpo_sac brhpo_brhpo
  brhpo_bench brhpo_experiments CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
if(BRHPO_WITH_RENDER)
  target_link_libraries(brhpo PRIVATE brhpo_render)
  target_compile_definitions(brhpo PRIVATE BRHPO_WITH_RENDER=1)
endif()
brhpo_target_defaults(brhpo)
