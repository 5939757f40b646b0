# Integration tests: a real pendulard on a free loopback port in a temporary
# directory, driven through the CLI binary and through the generated stubs.
add_executable(daemon_tests daemon_test.cpp bridge_rpc_test.cpp table_rpc_test.cpp)
target_link_libraries(daemon_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(daemon_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(daemon_tests PROPERTIES TIMEOUT 120)

add_executable(jobs_tests jobs_test.cpp)
target_link_libraries(jobs_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(jobs_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(jobs_tests PROPERTIES TIMEOUT 900)

add_executable(store_fault_tests store_faults_test.cpp)
target_link_libraries(store_fault_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(store_fault_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(store_fault_tests PROPERTIES TIMEOUT 600)

add_executable(limits_tests limits_test.cpp)
target_link_libraries(limits_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(limits_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(limits_tests PROPERTIES TIMEOUT 600)

# A client in another language: Python grpcio against the standard health service.
# Debian's interpreter, which is the one that sees Debian's python3-grpcio.
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME python_health_check
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/health_check.py $<TARGET_FILE:pendulard>)
set_tests_properties(python_health_check PROPERTIES TIMEOUT 60)

# The same proto from Python: messages from protoc, calls through grpcio.
add_test(NAME python_experiment_client
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python_client.py $<TARGET_FILE:pendulard>
                 $<TARGET_FILE:protobuf::protoc> ${PROJECT_SOURCE_DIR}/proto)
set_tests_properties(python_experiment_client PROPERTIES TIMEOUT 300)

# The Python package (client/python) installed into a venv and tested with pytest against a real daemon.
add_test(NAME python_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_package.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:pendulard> $<TARGET_FILE:pendular>)
set_tests_properties(python_package PROPERTIES TIMEOUT 600)
