brhpo_add_test(common_test
               SOURCES error_test.cc rng_test.cc log_test.cc trajectory_test.cc csv_test.cc
                       text_test.cc file_util_test.cc check_test.cc progress_test.cc
               LIBS brhpo_common)
