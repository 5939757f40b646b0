# pendular-run: in-process batch runner (no daemon). Binary: <build>/bin/pendular-run.
# With the service build it also has `pendular-run job` (a daemon job's spec file in, its result
# file out), which links the spec and result conversions of server/ (pendular_runner).
find_package(CLI11 CONFIG REQUIRED)
if(PENDULAR_BUILD_SERVICE)
  add_executable(pendular-run main.cpp job_command.cpp dir_sample_cache.cpp)
  target_compile_definitions(pendular-run PRIVATE PENDULAR_RUN_JOBS=1)
  target_link_libraries(pendular-run PRIVATE pendular_runner pendular_experiments pendular_units CLI11::CLI11)
else()
  add_executable(pendular-run main.cpp dir_sample_cache.cpp)
  target_link_libraries(pendular-run PRIVATE pendular_experiments pendular_units CLI11::CLI11)
endif()
target_compile_options(pendular-run PRIVATE ${PENDULAR_WARNINGS})
set_target_properties(pendular-run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
