# Dry DEM engine: plain C++20, no service dependencies.
add_library(pendular_dem STATIC
  particles.cpp
  psd.cpp
  packing_io.cpp
  periodic_cell.cpp
  pair_list.cpp
  scene.cpp
  force_kernel.cpp
  simd.cpp
  force_kernel_avx2.cpp
  force_kernel_avx512.cpp
  measurements.cpp
  loose_cloud.cpp
)
target_include_directories(pendular_dem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# -O3 and -fno-math-errno let sqrt inline in the pair loop; no -march (CI hardware may differ).
target_compile_options(pendular_dem PRIVATE ${PENDULAR_WARNINGS}
  $<$<CONFIG:Release>:-O3> -fno-math-errno)
# The AVX2 lanes of the dry kernel's pair pass, used only on CPUs that have AVX2 (runtime check).
# No FMA: a fused multiply-add would round differently from the portable build.
set_source_files_properties(force_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
# The AVX-512 lanes (8 pairs), used only on CPUs with AVX-512 F/DQ/VL. No -mfma, and
# -ffp-contract=off besides: a * b + c rounds twice, as in the portable build. The unit includes no
# Eigen (dem/packed_pair.h), whose headers refuse -mavx512f without -mfma.
set_source_files_properties(force_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
  "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off")
# The capillary law (core/wet's pendular_wet_law: the inline per-pair law, its parameters and
# setup checks) when core/wet is built; without it a scene refuses a capillary block.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_link_libraries(pendular_dem PUBLIC pendular_wet_law)
  target_compile_definitions(pendular_dem PRIVATE PENDULAR_DEM_WET=1)
endif()
