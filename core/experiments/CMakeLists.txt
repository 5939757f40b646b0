# Loading protocols over the DEM engine: the functions a daemon worker or pendular-run calls.
add_library(pendular_experiments STATIC
  material.cpp
  preparation.cpp
  stress_servo.cpp
  isotropic.cpp
  triaxial.cpp
  prepared_sample.cpp
  swcc.cpp
  bench_run.cpp
  mohr_coulomb.cpp
  fluid_choice.cpp
  validate.cpp
  csv.cpp
  vtk_recorder.cpp
  runner.cpp
  result_io.cpp
)
target_include_directories(pendular_experiments PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pendular>)
# nlohmann-json (header-only, Debian's nlohmann-json3-dev) writes the result layout's JSON.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(pendular_experiments PUBLIC pendular_dem pendular_io
                      PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(pendular_experiments PRIVATE ${PENDULAR_WARNINGS} $<$<CONFIG:Release>:-O3>)
# Wet protocols (FluidSpec.enabled) need the bridge tables and the capillary law.
if("wet" IN_LIST PENDULAR_CORE_PARTS)
  target_link_libraries(pendular_experiments PUBLIC pendular_wet pendular_capillary pendular_tables)
  target_compile_definitions(pendular_experiments PRIVATE PENDULAR_EXPERIMENTS_WET=1)
endif()
