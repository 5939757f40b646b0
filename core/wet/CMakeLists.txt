# Wet DEM pieces (pendular regime): per-pair capillary law over a scene bridge table, the
# neighbour range a meniscus mode needs, saturation / pendular-validity diagnostics and the
# capillary stresses of Section 4 (Eqs. 15-18). Plain C++20, no virtual calls on the pair path.
add_library(pendular_wet STATIC
  meniscus_mode.cpp
  capillary_params.cpp
  capillary_pair.cpp
  interaction_range.cpp
  saturation.cpp
  menisci_overlap.cpp
  wet_stress.cpp
)
target_include_directories(pendular_wet PUBLIC ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(pendular_wet PUBLIC pendular_dem pendular_tables pendular_bridge Eigen3::Eigen)
target_compile_options(pendular_wet PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_wet PUBLIC cxx_std_20)
