# robots: URDF -> RobotModel (tinyxml2 for the XML with line numbers, assimp for meshes,
# urdfdom's model types for the cross-check). Knows nothing of Bullet, OpenGL or the agent.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(assimp REQUIRED)

add_library(brhpo_robots STATIC
  loader/body_tree.cc
  loader/inertia_repair.cc
  loader/mesh_loader.cc
  loader/package_resolver.cc
  loader/robot_model.cc
  loader/robot_report.cc
  loader/shipped_robots.cc
  loader/simulation_check.cc
  loader/urdf_loader.cc
  loader/urdfdom_cross_check.cc
)
target_include_directories(brhpo_robots PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_robots
  PUBLIC brhpo_common Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 assimp::assimp nlohmann_json::nlohmann_json)
# Where the shipped models live (RobotsDir(); $BRHPO_ROBOTS_DIR overrides it).
target_compile_definitions(brhpo_robots PRIVATE
  BRHPO_ROBOTS_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/robots/models")
brhpo_target_defaults(brhpo_robots)
