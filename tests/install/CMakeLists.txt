# The installed tree used from another project (find_package(Pendular)); needs every program built,
# which ctest's run after the build guarantees.
if(TARGET pendular_experiments AND TARGET pendular_bridge)
  add_test(NAME install_downstream
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
  set_tests_properties(install_downstream PROPERTIES TIMEOUT 600)
endif()
