add_executable(experiments_tests
  isotropic_test.cpp
  triaxial_test.cpp
  units_test.cpp
)
target_link_libraries(experiments_tests PRIVATE pendular_experiments GTest::gtest_main)
target_compile_options(experiments_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(experiments_tests)
