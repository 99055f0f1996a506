# Tests of app/ (see tests/CMakeLists.txt for brhpo_add_test).
