# Dry DEM engine: plain C++20, no service dependencies.
add_library(pendular_dem STATIC
  particles.cpp
  psd.cpp
  packing_io.cpp
  periodic_cell.cpp
  pair_list.cpp
  scene.cpp
  force_kernel.cpp
  measurements.cpp
  loose_cloud.cpp
)
target_include_directories(pendular_dem PUBLIC ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(pendular_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# -O3 and -fno-math-errno let sqrt inline in the pair loop; no -march (CI hardware may differ).
target_compile_options(pendular_dem PRIVATE ${PENDULAR_WARNINGS}
  $<$<CONFIG:Release>:-O3> -fno-math-errno)
# The capillary law (core/wet's pendular_wet_law: the inline per-pair law, its parameters and
# setup checks) when core/wet is built; without it a scene refuses a capillary block.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_link_libraries(pendular_dem PUBLIC pendular_wet_law)
  target_compile_definitions(pendular_dem PRIVATE PENDULAR_DEM_WET=1)
endif()
