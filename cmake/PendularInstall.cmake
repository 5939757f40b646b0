# Install rules: `cmake --install build --prefix P` puts the programs in P/bin, the core libraries
# in P/lib, their headers in P/include/pendular/<part>/ (so `#include "bridge/bridge.h"` works as
# in the tree) and PendularConfig.cmake with the exported targets in P/lib/cmake/Pendular, for
#   find_package(Pendular REQUIRED)
#   target_link_libraries(app PRIVATE pendular::bridge)   # or ::tables, ::capillary, ::dem, ::wet, ::io, ::experiments
# The same pendular:: names exist in the tree (aliases), for a project that adds this one with
# add_subdirectory.
include(CMakePackageConfigHelpers)

set(_pendular_exported)
set(_pendular_parts)
foreach(lib bridge tables capillary dem wet io experiments)
  if(TARGET pendular_${lib})
    list(APPEND _pendular_exported pendular_${lib})
    list(APPEND _pendular_parts ${lib})
    set_target_properties(pendular_${lib} PROPERTIES EXPORT_NAME ${lib})
    add_library(pendular::${lib} ALIAS pendular_${lib})
  endif()
endforeach()

install(TARGETS ${_pendular_exported} EXPORT PendularTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pendular)
foreach(part IN LISTS PENDULAR_CORE_PARTS ITEMS capillary io)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/core/${part} AND (TARGET pendular_${part} OR part STREQUAL "wet"))
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/${part}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pendular/${part}
            FILES_MATCHING PATTERN "*.h" PATTERN "*.inc")
  endif()
endforeach()
install(EXPORT PendularTargets NAMESPACE pendular:: FILE PendularTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Pendular)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PendularConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/PendularConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Pendular)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/PendularConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/PendularConfig.cmake ${PROJECT_BINARY_DIR}/cmake/PendularConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Pendular)

foreach(program pendulard pendular pendular-run)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
