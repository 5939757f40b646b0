add_executable(cli_tests cli_args_test.cpp output_test.cpp)
target_link_libraries(cli_tests PRIVATE pendular_cli GTest::gtest_main)
target_compile_options(cli_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(cli_tests)
