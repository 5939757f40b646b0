# core/ is plain C++: no gRPC, no SQLite. Each sub-library owns its own CMakeLists.txt.
foreach(part IN LISTS PENDULAR_CORE_PARTS)
  # The per-pair capillary law, which core/dem applies and core/wet builds on: with the wet part.
  if(part STREQUAL "wet")
    add_subdirectory(capillary)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
  # Files for other tools (VTK records): part of the engine, built whenever core/dem is.
  if(part STREQUAL "dem")
    add_subdirectory(io)
  endif()
endforeach()
