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
# The wet kernel's lookup caches (needs core/wet's law and core/tables).
if(TARGET pendular_wet_law)
  add_executable(dem_wet_tests wet_kernel_test.cpp)
  target_link_libraries(dem_wet_tests PRIVATE pendular_dem pendular_wet_law GTest::gtest_main)
  target_compile_options(dem_wet_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(dem_wet_tests DISCOVERY_TIMEOUT 60)
endif()
# The same bitwise checks on the portable SSE2 lanes and on the AVX2 lanes (the default run takes
# the widest lanes the CPU has: AVX-512 where it has them).
add_test(NAME dem_tests_sse2_lanes COMMAND dem_tests --gtest_filter=Scene.Unmeasured*:Scene.ScalarAndBlocked*)
set_tests_properties(dem_tests_sse2_lanes PROPERTIES ENVIRONMENT PENDULAR_DEM_SIMD=sse2)
add_test(NAME dem_tests_avx2_lanes COMMAND dem_tests --gtest_filter=Scene.Unmeasured*:Scene.ScalarAndBlocked*:Scene.Particle*)
set_tests_properties(dem_tests_avx2_lanes PROPERTIES ENVIRONMENT PENDULAR_DEM_SIMD=avx2)
