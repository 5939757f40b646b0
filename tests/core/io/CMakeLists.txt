add_executable(io_tests vtk_test.cpp)
target_link_libraries(io_tests PRIVATE pendular_io GTest::gtest_main)
target_compile_options(io_tests PRIVATE ${PENDULAR_WARNINGS})
gtest_discover_tests(io_tests)

# pendular-run --vtk read back by VTK's own readers (Debian's python3-vtk9, Debian's interpreter).
if(TARGET pendular-run)
  find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME vtk_readback COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/vtk_readback.py
                                     $<TARGET_FILE:pendular-run>)
  set_tests_properties(vtk_readback PROPERTIES TIMEOUT 600)
endif()
