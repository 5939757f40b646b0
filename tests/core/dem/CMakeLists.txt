add_executable(dem_tests
  contact_law_test.cpp
  law_test.cpp
  periodic_test.cpp
  stress_test.cpp
  psd_io_test.cpp
  scene_test.cpp
)
target_link_libraries(dem_tests PRIVATE pendular_dem GTest::gtest_main)
target_compile_options(dem_tests PRIVATE ${PENDULAR_WARNINGS})
target_compile_definitions(dem_tests PRIVATE PENDULAR_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
# Passive OpenMP waits: ctest runs tests side by side on few cores, where spinning threads of a
# two-thread scene would starve each other (results do not depend on it, only time).
gtest_discover_tests(dem_tests PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# The wet kernel's lookup caches (needs core/wet's law and core/tables).
if(TARGET pendular_capillary)
  add_executable(dem_wet_tests wet_kernel_test.cpp)
  target_link_libraries(dem_wet_tests PRIVATE pendular_dem pendular_capillary GTest::gtest_main)
  target_compile_options(dem_wet_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(dem_wet_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endif()
# The units compiled for wider instruction sets define no weak symbol (no inline function with
# external linkage compiled for a wider set than its callers).
add_test(NAME dem_wide_units_define_no_weak_symbols
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_weak_symbols.sh $<TARGET_OBJECTS:pendular_dem_avx2>
                 $<TARGET_OBJECTS:pendular_dem_avx512> $<TARGET_OBJECTS:pendular_tables_avx2>)
