# DEM engine: plain C++20, no service dependencies.
#
# The pair kernel's pass 1 and the integration are compiled once per instruction set, each in its
# own unit with that set's flags (kernel_table.h: PENDULAR_DEM_ISAS), and chosen once per scene
# through a table. No -march elsewhere (CI hardware may differ). No FMA anywhere: a fused
# multiply-add rounds differently, and every set must give the portable build's bits.
# The wide units are object libraries so that a test can check they define no weak (COMDAT)
# symbol: an inline function with external linkage compiled there could be the copy the linker
# keeps for every caller, and run AVX instructions on a CPU without them.
set(_pendular_dem_isa_sse2 "")
set(_pendular_dem_isa_avx2 "-mavx2;-mno-fma;-ffp-contract=off")
# The AVX-512 unit includes no Eigen (whose headers refuse -mavx512f without -mfma).
set(_pendular_dem_isa_avx512 "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off")
foreach(isa sse2 avx2 avx512)
  add_library(pendular_dem_${isa} OBJECT force_kernel_${isa}.cpp)
  target_include_directories(pendular_dem_${isa} PRIVATE ${PROJECT_SOURCE_DIR}/core)
  target_link_libraries(pendular_dem_${isa} PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_compile_options(pendular_dem_${isa} PRIVATE ${PENDULAR_WARNINGS} $<$<CONFIG:Release>:-O3> -fno-math-errno
                         ${_pendular_dem_isa_${isa}})
  target_compile_features(pendular_dem_${isa} PRIVATE cxx_std_20)
endforeach()

add_library(pendular_dem STATIC
  particles.cpp
  psd.cpp
  packing_io.cpp
  periodic_cell.cpp
  pair_list.cpp
  scene.cpp
  scene_state.cpp
  scene_io.cpp
  force_kernel.cpp
  halo.cpp
  kernel_table.cpp
  law/law_params.cpp
  law/law_eval.cpp
  simd.cpp
  measurements.cpp
  loose_cloud.cpp
  $<TARGET_OBJECTS:pendular_dem_sse2>
  $<TARGET_OBJECTS:pendular_dem_avx2>
  $<TARGET_OBJECTS:pendular_dem_avx512>
)
target_include_directories(pendular_dem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# -O3 and -fno-math-errno let sqrt inline in the pair loop.
target_compile_options(pendular_dem PRIVATE ${PENDULAR_WARNINGS}
  $<$<CONFIG:Release>:-O3> -fno-math-errno)
# The capillary law (core/capillary: the per-pair law, its parameters and setup checks) when the wet
# part is built; without it a scene refuses a capillary block.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_link_libraries(pendular_dem PUBLIC pendular_capillary)
  target_compile_definitions(pendular_dem PRIVATE PENDULAR_DEM_WET=1)
  foreach(isa sse2 avx2 avx512)
    target_link_libraries(pendular_dem_${isa} PRIVATE pendular_capillary)
  endforeach()
endif()
