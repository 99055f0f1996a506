# The dependency direction and the format are checked, not hoped for.
add_test(NAME deps.includes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh ${PROJECT_SOURCE_DIR})
add_test(NAME deps.includes_selftest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_selftest.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh)
add_test(NAME lint.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(deps.includes deps.includes_selftest lint.format PROPERTIES LABELS lint)
