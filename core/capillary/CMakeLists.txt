# The capillary law over one pair (pendular regime): a meniscus's state and life cycle per mode,
# its force from the scene's bridge table, the law's parameters and the setup checks, and the
# neighbour range a mode needs. What both core/dem (which applies the law in its kernel) and
# core/wet (saturation, capillary stresses over a scene) need: dem depends on it, wet on dem, never
# back. Needs core/tables.
add_library(pendular_capillary STATIC
  meniscus_mode.cpp
  capillary_params.cpp
  capillary_pair.cpp
  interaction_range.cpp
)
target_include_directories(pendular_capillary PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_capillary PUBLIC pendular_tables pendular_bridge)
target_compile_options(pendular_capillary PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_capillary PUBLIC cxx_std_20)
