# Parsing of quantities with units, shared by pendular and pendular-run.
add_library(pendular_units STATIC units.cpp)
target_include_directories(pendular_units PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(pendular_units PRIVATE ${PENDULAR_WARNINGS})
