# Fuzz harness (a bounded, deterministic mutation driver; no libFuzzer needed). The targets are a
# library shared by the bounded test run here and the long run in bench/fuzz.
add_library(pendular_fuzz_targets STATIC driver.cpp mutate.cpp targets.cpp)
target_include_directories(pendular_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pendular_fuzz_targets PUBLIC pendular_services pendular_tables)
target_compile_options(pendular_fuzz_targets PRIVATE ${PENDULAR_WARNINGS})

add_executable(fuzz_tests fuzz_test.cpp)
target_link_libraries(fuzz_tests PRIVATE pendular_fuzz_targets GTest::gtest_main)
target_compile_options(fuzz_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(fuzz_tests PROPERTIES TIMEOUT 300)
