add_executable(cli_tests cli_args_test.cpp output_test.cpp)
target_link_libraries(cli_tests PRIVATE pendular_cli GTest::gtest_main)
target_compile_options(cli_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(cli_tests)

# The one unit parser of pendular and pendular-run (client/units).
add_executable(units_tests units_test.cpp)
target_link_libraries(units_tests PRIVATE pendular_units GTest::gtest_main)
target_compile_options(units_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(units_tests)
