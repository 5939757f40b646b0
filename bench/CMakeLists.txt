# Benchmark programs: built, never run as tests. One folder per subject.
foreach(part IN LISTS PENDULAR_CORE_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
