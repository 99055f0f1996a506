# Tests of render/ (see tests/CMakeLists.txt for brhpo_add_test). They need OSMesa: a build
# with BRHPO_WITH_RENDER=ON that cannot create a context FAILS them, it never skips.
if(NOT BRHPO_WITH_RENDER)
  # A build configured without rendering: the render tests are reported as skipped (ctest
  # prints "Skipped" and counts them), and the commands must say why they cannot run.
  message(STATUS "brhpo: BRHPO_WITH_RENDER=OFF, the render tests are skipped")
  add_test(NAME render_tests_skipped
    COMMAND sh -c "echo 'render tests skipped: configured with BRHPO_WITH_RENDER=OFF'; exit 77")
  set_tests_properties(render_tests_skipped PROPERTIES SKIP_RETURN_CODE 77 LABELS unit)
  add_test(NAME render_commands_say_why
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/render_disabled_check.sh $<TARGET_FILE:brhpo>)
  set_tests_properties(render_commands_say_why PROPERTIES LABELS unit)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
brhpo_add_test(render_scene_test SOURCES scene_renderer_test.cc LIBS brhpo_render)
brhpo_add_test(render_overlay_test SOURCES overlay_test.cc LIBS brhpo_render)
brhpo_add_test(render_video_test SOURCES video_writer_test.cc LIBS brhpo_render
  opencv_core opencv_videoio)
target_include_directories(render_video_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
brhpo_add_test(render_plot_test SOURCES plot_test.cc LIBS brhpo_render)
brhpo_add_test(render_world_preview_test SOURCES world_preview_test.cc LIBS brhpo_render brhpo_worlds)
brhpo_add_test(render_map_test SOURCES map_test.cc LIBS brhpo_render brhpo_worlds)
brhpo_add_test(render_episode_test SOURCES episode_render_test.cc LIBS brhpo_render brhpo_worlds)

# The commands, run through the `brhpo` binary (the last test trains a few hundred steps).
brhpo_add_test(render_cli_test SOURCES render_cli_test.cc LIBS brhpo_common
  opencv_core opencv_imgcodecs opencv_videoio TIMEOUT 120)
target_include_directories(render_cli_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(render_cli_test brhpo)
target_compile_definitions(render_cli_test PRIVATE BRHPO_BINARY="$<TARGET_FILE:brhpo>")
