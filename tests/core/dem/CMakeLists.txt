add_executable(dem_tests
  contact_law_test.cpp
  periodic_test.cpp
  stress_test.cpp
  psd_io_test.cpp
  scene_test.cpp
)
target_link_libraries(dem_tests PRIVATE pendular_dem GTest::gtest_main)
target_compile_options(dem_tests PRIVATE ${PENDULAR_WARNINGS})
target_compile_definitions(dem_tests PRIVATE PENDULAR_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
gtest_discover_tests(dem_tests)
