# Wet DEM over a scene (pendular regime): saturation and pendular-validity diagnostics, menisci
# overlaps and the capillary stresses of Section 4 (Eqs. 15-18). The per-pair law itself is
# core/capillary (which core/dem applies); this library builds on core/dem.
add_library(pendular_wet STATIC
  saturation.cpp
  menisci_overlap.cpp
  wet_stress.cpp
  scene_state.cpp
)
target_include_directories(pendular_wet PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_wet PUBLIC pendular_capillary pendular_dem pendular_tables pendular_bridge Eigen3::Eigen)
target_compile_options(pendular_wet PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_wet PUBLIC cxx_std_20)
