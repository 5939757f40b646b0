# Scene bridge tables: precomputed stable branches interpolated in (r, u*, d*). Plain C++20.
add_library(pendular_tables STATIC
  accuracy.cpp
  bridge_table.cpp
  build.cpp
  column.cpp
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
