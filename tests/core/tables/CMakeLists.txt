add_executable(tables_tests
  spec_test.cpp
  table_test.cpp
  serialize_test.cpp
  export_test.cpp
  grading_test.cpp
  derived_test.cpp
)
target_link_libraries(tables_tests PRIVATE pendular_tables GTest::gtest_main)
target_compile_options(tables_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(tables_tests DISCOVERY_TIMEOUT 60)
