# Files for other tools: VTK XML records of a scene (particles, contacts, menisci, the cell) for
# ParaView. Plain C++20 over core/dem (and core/wet's law for the menisci, when built).
add_library(pendular_io STATIC
  vtk_xml.cpp
  vtk_frame.cpp
  vtk_series.cpp
)
target_include_directories(pendular_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_io PUBLIC pendular_dem)
target_compile_options(pendular_io PRIVATE ${PENDULAR_WARNINGS})
target_compile_features(pendular_io PUBLIC cxx_std_20)
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_link_libraries(pendular_io PUBLIC pendular_capillary)
  target_compile_definitions(pendular_io PRIVATE PENDULAR_IO_WET=1)
endif()
