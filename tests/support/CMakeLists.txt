# Shared test support: child processes and a real daemon on a free port.
add_library(pendular_test_support STATIC process.cpp)
target_include_directories(pendular_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pendular_test_support PRIVATE
  PENDULARD_PATH="$<TARGET_FILE:pendulard>" PENDULAR_PATH="$<TARGET_FILE:pendular>"
  PENDULAR_RUN_PATH="$<TARGET_FILE:pendular-run>" PENDULAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(pendular_test_support PRIVATE ${PENDULAR_WARNINGS})
add_dependencies(pendular_test_support pendulard pendular pendular-run)
