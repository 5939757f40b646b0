# Wet DEM pieces (pendular regime): per-pair capillary law over a scene bridge table, the
# neighbour range a meniscus mode needs, saturation / pendular-validity diagnostics and the
# capillary stresses of Section 4 (Eqs. 15-18). Plain C++20, no virtual calls on the pair path.
#
# Two libraries, so that core/dem can call the law without a dem <-> wet link cycle:
#  * pendular_wet_law: the per-pair law, its parameters and the setup checks (mode, params,
#    capillary_pair, pair_domain_error, check_radii, interaction_range). Needs tables only;
#    pendular_dem links it.
#  * pendular_wet: the rest (saturation, menisci overlap, capillary stresses); links pendular_dem.
add_library(pendular_wet_law STATIC
  meniscus_mode.cpp
  capillary_params.cpp
  capillary_pair.cpp
  interaction_range.cpp
)
target_include_directories(pendular_wet_law PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_wet_law PUBLIC pendular_tables pendular_bridge)
target_compile_options(pendular_wet_law PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_wet_law PUBLIC cxx_std_20)

add_library(pendular_wet STATIC
  saturation.cpp
  menisci_overlap.cpp
  wet_stress.cpp
  scene_state.cpp
)
target_include_directories(pendular_wet PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_wet PUBLIC pendular_wet_law pendular_dem pendular_tables pendular_bridge Eigen3::Eigen)
target_compile_options(pendular_wet PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_wet PUBLIC cxx_std_20)
