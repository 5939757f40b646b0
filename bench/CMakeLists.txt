# Benchmark programs: built, never run as tests. One folder per subject.
foreach(part IN LISTS PENDULAR_CORE_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
# The long fuzz run needs the service layer and the test harness's targets.
if(PENDULAR_BUILD_SERVICE AND PENDULAR_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
