# Scene bridge tables: precomputed stable branches interpolated in (r, u*, d*). Plain C++20.
#
# The lookup kernels are compiled once per instruction set, each in its own unit with that set's
# flags, and chosen once per process (lookup_kernels.h), as core/dem does its pair kernels. The
# AVX2 + FMA unit is an object library so that a test can check it defines no weak symbol. GCC
# contracts a * b + c into FMA in that unit (its default for C++ with -mfma), as it did in the
# target("avx2,fma") functions this unit replaced: same bits as before.
add_library(pendular_tables_avx2 OBJECT lookup_avx2.cpp)
target_include_directories(pendular_tables_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(pendular_tables_avx2 PRIVATE pendular_bridge)
target_compile_options(pendular_tables_avx2 PRIVATE ${PENDULAR_WARNINGS} -mavx2 -mfma)
target_compile_features(pendular_tables_avx2 PRIVATE cxx_std_20)

add_library(pendular_tables STATIC
  lookup_portable.cpp
  $<TARGET_OBJECTS:pendular_tables_avx2>
  accuracy.cpp
  bridge_table.cpp
  build.cpp
  column.cpp
  derived.cpp
  domain.cpp
  export.cpp
  interpolate.cpp
  serialize.cpp
  spec.cpp
  validation.cpp
)
target_include_directories(pendular_tables PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_tables PUBLIC pendular_bridge PRIVATE Threads::Threads)
target_compile_options(pendular_tables PRIVATE ${PENDULAR_WARNINGS})
target_compile_features(pendular_tables PUBLIC cxx_std_20)
