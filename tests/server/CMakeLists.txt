add_executable(store_tests store_test.cpp)
target_link_libraries(store_tests PRIVATE pendular_store SQLite::SQLite3 GTest::gtest_main)
target_compile_options(store_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(store_tests)

add_executable(table_cache_tests table_cache_test.cpp)
target_link_libraries(table_cache_tests PRIVATE pendular_services GTest::gtest_main)
target_compile_options(table_cache_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(table_cache_tests PROPERTIES TIMEOUT 300)

add_executable(experiment_spec_tests experiment_spec_test.cpp vtk_packing_spec_test.cpp)
target_link_libraries(experiment_spec_tests PRIVATE pendular_services GTest::gtest_main)
target_compile_options(experiment_spec_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(experiment_spec_tests)

add_executable(runner_tests runner_test.cpp)
target_link_libraries(runner_tests PRIVATE pendular_services pendular_result_layout GTest::gtest_main)
target_compile_options(runner_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(runner_tests PROPERTIES TIMEOUT 300)
