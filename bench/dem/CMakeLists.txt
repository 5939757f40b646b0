# DEM throughput benchmark (not a test): particle-steps per second on the peer-bench packings.
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE pendular_dem)
target_compile_options(dem_bench PRIVATE ${PENDULAR_WARNINGS})
set_target_properties(dem_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Wet vs dry step cost on the same packing (needs core/wet).
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  add_executable(wet_bench wet_bench.cpp)
  target_link_libraries(wet_bench PRIVATE pendular_experiments)
  target_compile_options(wet_bench PRIVATE ${PENDULAR_WARNINGS})
  set_target_properties(wet_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  # A campaign of wet triaxial tests with and without the prepared-sample cache.
  add_executable(sample_cache_bench sample_cache_bench.cpp)
  target_link_libraries(sample_cache_bench PRIVATE pendular_experiments)
  target_compile_options(sample_cache_bench PRIVATE ${PENDULAR_WARNINGS})
  set_target_properties(sample_cache_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
