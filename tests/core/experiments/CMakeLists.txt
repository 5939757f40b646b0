add_executable(experiments_tests
  determinism_test.cpp
  isotropic_test.cpp
  triaxial_test.cpp
  units_test.cpp
)
target_link_libraries(experiments_tests PRIVATE pendular_experiments GTest::gtest_main)
target_compile_options(experiments_tests PRIVATE ${PENDULAR_WARNINGS})
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_compile_definitions(experiments_tests PRIVATE PENDULAR_EXPERIMENTS_WET=1)
endif()
gtest_discover_tests(experiments_tests PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# Suction paths (SWCC) need the wet DEM.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  add_executable(swcc_tests swcc_test.cpp)
  target_link_libraries(swcc_tests PRIVATE pendular_experiments GTest::gtest_main)
  target_compile_options(swcc_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(swcc_tests DISCOVERY_TIMEOUT 60)
endif()
