# Tests of worlds/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(worlds_loader_test
  SOURCES world_loader_test.cc world_geometry_test.cc shipped_worlds_test.cc world_report_test.cc
  LIBS brhpo_worlds)

# The `brhpo world` commands end to end, on the real executable.
add_test(NAME worlds.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:brhpo>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(worlds.cli PROPERTIES LABELS smoke TIMEOUT 60)

# Acceptance: a maze written by hand from worlds/README.md trains with `brhpo train --world`.
add_test(NAME worlds.train_hand_written_maze
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_hand_maze_test.sh $<TARGET_FILE:brhpo>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(worlds.train_hand_written_maze PROPERTIES LABELS smoke TIMEOUT 60)

# Acceptance: Bullet's KUKA iiwa (../shared/testdata, read in place) trains from a world file.
add_test(NAME worlds.train_third_party_arm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_third_party_arm_test.sh $<TARGET_FILE:brhpo>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(worlds.train_third_party_arm PROPERTIES LABELS smoke TIMEOUT 120
  SKIP_RETURN_CODE 77)
