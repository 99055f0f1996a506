# robots: URDF -> RobotModel (tinyxml2 for the XML with line numbers, assimp for meshes,
# urdfdom's model types for the cross-check). Knows nothing of Bullet, OpenGL or the agent.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(assimp REQUIRED)

add_library(brhpo_robots STATIC
  loader/body_tree.cc
  loader/inertia_repair.cc
  loader/mesh_loader.cc
  loader/mesh_wire.cc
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
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
# Where the shipped models live (RobotsDir(); $BRHPO_ROBOTS_DIR overrides it), and the mesh
# import program this build makes (MeshImporterPath(); one beside the running program comes
# first, $BRHPO_MESH_IMPORTER before both).
target_compile_definitions(brhpo_robots PRIVATE
  BRHPO_ROBOTS_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/robots/models"
  BRHPO_MESH_IMPORTER_DEFAULT="$<TARGET_FILE:brhpo-mesh-import>")
brhpo_target_defaults(brhpo_robots)

# brhpo-mesh-import: assimp in a process of its own (loader/mesh_import_main.cc). It goes beside
# the brhpo executable, and every program that loads robots needs it built.
add_executable(brhpo-mesh-import loader/mesh_import_main.cc loader/mesh_wire.cc)
target_include_directories(brhpo-mesh-import PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo-mesh-import PRIVATE brhpo_common Eigen3::Eigen assimp::assimp)
set_target_properties(brhpo-mesh-import PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
if(BRHPO_FUZZ)
  # Its code carries libFuzzer's coverage hooks like every target's; their runtime, no main.
  target_link_options(brhpo-mesh-import PRIVATE -fsanitize=fuzzer-no-link)
endif()
brhpo_target_defaults(brhpo-mesh-import)
add_dependencies(brhpo_robots brhpo-mesh-import)
