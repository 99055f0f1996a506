# sim/physics: the only Bullet code (RobotModel -> btMultiBody, stepping, state).
#
# Bullet comes in float and double precision builds (both in Debian). The choice is measured
# (README.md, "Physics"); BRHPO_BULLET_DOUBLE switches to the double-precision libraries.
option(BRHPO_BULLET_DOUBLE "Link the double-precision Bullet (bullet-float64)" OFF)
if(BRHPO_BULLET_DOUBLE)
  pkg_check_modules(BRHPO_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
else()
  pkg_check_modules(BRHPO_BULLET REQUIRED IMPORTED_TARGET bullet)
endif()

add_library(brhpo_physics STATIC
  joint_rows_constraint.cc
  physics_world.cc
)
target_include_directories(brhpo_physics PUBLIC ${PROJECT_SOURCE_DIR})
# Bullet is private: no Bullet type appears in the public header. Its include directories come
# from an imported target, so they are SYSTEM includes (their warnings do not fail the build).
target_link_libraries(brhpo_physics
  PUBLIC brhpo_robots brhpo_sim brhpo_common Eigen3::Eigen
  PRIVATE PkgConfig::BRHPO_BULLET)
brhpo_target_defaults(brhpo_physics)
