# The per-pair capillary law (core/capillary): modes, life cycle, force from the table, range.
add_executable(capillary_tests
  meniscus_mode_test.cpp
  capillary_pair_test.cpp
  interaction_range_test.cpp
)
target_link_libraries(capillary_tests PRIVATE pendular_capillary pendular_dem GTest::gtest_main)
target_compile_options(capillary_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(capillary_tests DISCOVERY_TIMEOUT 60)
