add_executable(bridge_tests
  test_validate.cpp
  test_solve.cpp
  test_branch.cpp
  test_closed_forms.cpp
  test_meniscus_stress.cpp
  test_physical.cpp
)
target_link_libraries(bridge_tests PRIVATE pendular_bridge GTest::gtest_main)
target_compile_options(bridge_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(bridge_tests DISCOVERY_TIMEOUT 60)
