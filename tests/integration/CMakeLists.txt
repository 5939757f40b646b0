# Integration tests: a real pendulard on a free loopback port in a temporary
# directory, driven through the CLI binary and through the generated stubs.
add_executable(daemon_tests daemon_test.cpp bridge_rpc_test.cpp)
target_link_libraries(daemon_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(daemon_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(daemon_tests PROPERTIES TIMEOUT 120)
