add_executable(bridge_bench bridge_bench.cpp)
target_link_libraries(bridge_bench PRIVATE pendular_bridge)
target_compile_options(bridge_bench PRIVATE ${PENDULAR_WARNINGS})
