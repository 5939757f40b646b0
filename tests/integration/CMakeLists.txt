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

add_executable(sample_cache_daemon_tests sample_cache_test.cpp)
target_link_libraries(sample_cache_daemon_tests PRIVATE pendular_test_support pendular_proto SQLite::SQLite3
                      GTest::gtest_main)
target_compile_options(sample_cache_daemon_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(sample_cache_daemon_tests PROPERTIES TIMEOUT 600)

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

# The Slurm executor against a real single-node Slurm: the fixture starts it (deploy/slurm-local.sh,
# idempotent) before and stops it after; the tests share it one at a time (the requeue test
# restarts slurmd). A cluster that cannot start makes them skip, saying what the script said.
set(PENDULAR_SLURM_START_LOG ${PROJECT_BINARY_DIR}/slurm-start.log)
add_test(NAME slurm_cluster_start
         COMMAND /bin/sh -c "${PROJECT_SOURCE_DIR}/deploy/slurm-local.sh start > ${PENDULAR_SLURM_START_LOG} 2>&1; cat ${PENDULAR_SLURM_START_LOG}; exit 0")
add_test(NAME slurm_cluster_stop COMMAND ${PROJECT_SOURCE_DIR}/deploy/slurm-local.sh stop)
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster TIMEOUT 300)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 120)
add_executable(cluster_tests cluster_test.cpp)
target_link_libraries(cluster_tests PRIVATE pendular_test_support pendular_proto SQLite::SQLite3
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(cluster_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(cluster_tests PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster
                     ENVIRONMENT PENDULAR_SLURM_START_LOG=${PENDULAR_SLURM_START_LOG})

# TLS and tokens: a throwaway CA and server certificate made with openssl.
add_executable(tls_tests tls_test.cpp)
target_link_libraries(tls_tests PRIVATE pendular_test_support GTest::gtest_main)
target_compile_options(tls_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(tls_tests PROPERTIES TIMEOUT 120)

# The Python client over TLS with tokens (pendular_secure.py: a helper the Python package can adopt).
add_test(NAME python_tls_client
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python_tls.py $<TARGET_FILE:pendulard>
                 $<TARGET_FILE:protobuf::protoc> ${CMAKE_SOURCE_DIR}/proto)
set_tests_properties(python_tls_client PROPERTIES TIMEOUT 120)

# One result layout for pendular-run and the daemon.
add_executable(layout_tests layout_test.cpp)
target_link_libraries(layout_tests PRIVATE pendular_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(layout_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(layout_tests PROPERTIES TIMEOUT 300)

# A job's VTK records and its own packing through the daemon: pendular submit --packing
# --vtk-interval, pendular results --vtk, read back with Debian's python3-vtk9; damage is DATA_LOSS.
add_test(NAME vtk_packing_daemon
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/vtk_packing_daemon.py $<TARGET_FILE:pendulard>
                 $<TARGET_FILE:pendular>)
set_tests_properties(vtk_packing_daemon PROPERTIES TIMEOUT 600)

add_executable(reproduce_tests reproduce_test.cpp)
target_link_libraries(reproduce_tests PRIVATE pendular_test_support pendular_proto nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(reproduce_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(reproduce_tests PROPERTIES TIMEOUT 900)

# Defaults that give the paper's science: wet by default, the unit rule (CLI, daemon, pendular-run).
add_executable(defaults_tests defaults_test.cpp)
target_link_libraries(defaults_tests PRIVATE pendular_test_support pendular_proto GTest::gtest_main)
target_compile_options(defaults_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(defaults_tests PROPERTIES TIMEOUT 600)
