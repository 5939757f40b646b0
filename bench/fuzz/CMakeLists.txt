# The long fuzz run (figures in docs/fuzz.md); the targets live with the bounded run in tests/fuzz.
if(TARGET pendular_fuzz_targets)
  add_executable(fuzz_bench fuzz_bench.cpp)
  target_link_libraries(fuzz_bench PRIVATE pendular_fuzz_targets CLI11::CLI11)
  target_compile_options(fuzz_bench PRIVATE ${PENDULAR_WARNINGS})
endif()
