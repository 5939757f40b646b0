# Laplace-Young capillary bridge solver: plain C++20, Boost headers only (Math quadrature rules,
# Odeint for the independent arc-length check).
find_package(Boost 1.74 REQUIRED)

add_library(pendular_bridge STATIC
  state.cpp
  accuracy.cpp
  validate.cpp
  delta2.cpp
  fast.cpp
  reference.cpp
  arclength.cpp
  solve.cpp
  branch.cpp
  closed_forms.cpp
  meniscus_stress.cpp
)
target_include_directories(pendular_bridge PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
target_link_libraries(pendular_bridge PUBLIC Boost::headers Eigen3::Eigen)
# -fno-math-errno: the solver never reads errno; without it GCC keeps a library call behind every
# sqrt and cannot fuse sin/cos pairs, which costs ~15% of a fast solve.
target_compile_options(pendular_bridge PRIVATE ${PENDULAR_WARNINGS} -fno-math-errno)
target_compile_features(pendular_bridge PUBLIC cxx_std_20)
