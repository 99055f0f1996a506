# The `brhpo` command line, run as a user runs it.
brhpo_add_test(app_cli_test SOURCES cli_test.cc)
add_dependencies(app_cli_test brhpo)
target_compile_definitions(app_cli_test PRIVATE BRHPO_BINARY="$<TARGET_FILE:brhpo>"
                                                BRHPO_VERSION="${PROJECT_VERSION}")
