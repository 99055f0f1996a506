# render: OSMesa scene renderer, trajectory overlays, video, PNG and plot writers.
# The only module that includes OSMesa/OpenGL/OpenCV headers; its public headers include none.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(brhpo_render STATIC
  camera.cc
  episode_render.cc
  gl_context.cc
  image.cc
  map_legend.cc
  overlay.cc
  plot.cc
  scene_renderer.cc
  trajectory_video.cc
  video_writer.cc
  world_scene.cc
)
target_include_directories(brhpo_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(brhpo_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(brhpo_render
  PUBLIC brhpo_sim brhpo_common brhpo_worlds Eigen3::Eigen
  PRIVATE Threads::Threads PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
brhpo_target_defaults(brhpo_render)
