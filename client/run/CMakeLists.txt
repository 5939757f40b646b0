# pendular-run: in-process batch runner (no daemon, no gRPC). Binary: <build>/bin/pendular-run.
find_package(CLI11 CONFIG REQUIRED)
add_executable(pendular-run main.cpp)
target_link_libraries(pendular-run PRIVATE pendular_experiments CLI11::CLI11)
target_compile_options(pendular-run PRIVATE ${PENDULAR_WARNINGS})
set_target_properties(pendular-run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
