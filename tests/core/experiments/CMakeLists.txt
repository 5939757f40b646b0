add_executable(experiments_tests
  determinism_test.cpp
  isotropic_test.cpp
  triaxial_test.cpp
  packing_test.cpp
  vtk_recorder_test.cpp
  mohr_coulomb_test.cpp
)
target_link_libraries(experiments_tests PRIVATE pendular_experiments GTest::gtest_main)
target_compile_options(experiments_tests PRIVATE ${PENDULAR_WARNINGS})
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_compile_definitions(experiments_tests PRIVATE PENDULAR_EXPERIMENTS_WET=1)
endif()
gtest_discover_tests(experiments_tests PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# Suction paths (SWCC) need the wet DEM.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  add_executable(swcc_tests swcc_test.cpp)
  target_link_libraries(swcc_tests PRIVATE pendular_experiments GTest::gtest_main)
  target_compile_options(swcc_tests PRIVATE ${PENDULAR_WARNINGS})
  gtest_discover_tests(swcc_tests DISCOVERY_TIMEOUT 60)
endif()

# pendular-run --packing as a user runs it (a peer-bench packing, its LAMMPS twin, bad files).
if(TARGET pendular-run)
  find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME packing_cli COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/packing_cli.py
                                    $<TARGET_FILE:pendular-run> ${PROJECT_SOURCE_DIR}/../shared)
  set_tests_properties(packing_cli PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  if("wet" IN_LIST PENDULAR_CORE_PARTS)
    add_test(NAME sample_cache_cli COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sample_cache_cli.py
                                          $<TARGET_FILE:pendular-run>)
    set_tests_properties(sample_cache_cli PROPERTIES TIMEOUT 300)
    # bench/wet/table2.sh on 100 particles (pendular-run in the build's bin/).
    add_test(NAME table2_script COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/table2_script.sh ${PROJECT_SOURCE_DIR}
                                        $<TARGET_FILE_DIR:pendular-run>/..)
    set_tests_properties(table2_script PROPERTIES TIMEOUT 300)
  endif()
endif()
