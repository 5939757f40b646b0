# The installed tree used from another project (find_package(Pendular)); needs every program built,
# which ctest's run after the build guarantees. It checks the programs this build makes (a core-only
# build, e.g. deploy/test.sh --sanitize, has no pendulard) and builds the downstream project with
# this build's flags (a sanitized library needs its runtime at the downstream link too).
if(TARGET pendular_experiments AND TARGET pendular_bridge)
  set(_programs "")
  foreach(p pendulard pendular pendular-run)
    if(TARGET ${p})
      list(APPEND _programs bin/${p})
    endif()
  endforeach()
  string(REPLACE ";" "," _programs "${_programs}")
  add_test(NAME install_downstream
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DCXX=${CMAKE_CXX_COMPILER}
                   "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" -DPROGRAMS=${_programs}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
  set_tests_properties(install_downstream PROPERTIES TIMEOUT 600)
endif()
