# ctest install_downstream: `cmake --install` the build tree into a fresh prefix, configure and
# build tests/install/downstream against it with find_package(Pendular), and run it (one bridge
# solve, one validator answer).
# Inputs: -DBUILD_DIR -DSOURCE_DIR -DWORK_DIR -DCXX -DCXX_FLAGS -DPROGRAMS (comma-separated bin/NAME)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
string(REPLACE "," ";" programs "${PROGRAMS}")
foreach(f include/pendular/bridge/solve.h include/pendular/experiments/validate.h lib/cmake/Pendular/PendularConfig.cmake
          ${programs})
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
step("configure downstream" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/downstream -B ${WORK_DIR}/build
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release
     "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
step("build downstream" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step("run downstream" ${WORK_DIR}/build/downstream)
message(STATUS "downstream says:\n${last_output}")
if(NOT last_output MATCHES "validator: triaxial.confining_pa must be in")
  message(FATAL_ERROR "unexpected output: ${last_output}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
