add_executable(wet_tests
  diagnostics_test.cpp
  wet_stress_test.cpp
  dem_wiring_test.cpp
)
target_link_libraries(wet_tests PRIVATE pendular_wet GTest::gtest_main)
target_compile_options(wet_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(wet_tests DISCOVERY_TIMEOUT 60)
# The wet protocols of core/experiments (FluidSpec.enabled), when that part is built.
if(TARGET pendular_experiments)
  add_executable(wet_experiments_tests wet_experiments_test.cpp)
  target_link_libraries(wet_experiments_tests PRIVATE pendular_experiments pendular_wet GTest::gtest_main)
  target_compile_options(wet_experiments_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(wet_experiments_tests DISCOVERY_TIMEOUT 60)
endif()
# The triaxial test's prepared-sample cache (a wet test starting from a cached dry sample).
if(TARGET pendular_experiments)
  add_executable(sample_cache_tests sample_cache_test.cpp)
  target_link_libraries(sample_cache_tests PRIVATE pendular_experiments pendular_wet GTest::gtest_main)
  target_compile_options(sample_cache_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(sample_cache_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endif()
