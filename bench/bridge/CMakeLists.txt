add_executable(bridge_bench bridge_bench.cpp)
target_link_libraries(bridge_bench PRIVATE pendular_bridge)
target_compile_options(bridge_bench PRIVATE ${PENDULAR_WARNINGS})

# The accuracy contract (core/bridge/accuracy.h) measured over the whole validated domain.
add_executable(contract_bench contract_bench.cpp)
target_link_libraries(contract_bench PRIVATE pendular_bridge)
target_compile_options(contract_bench PRIVATE ${PENDULAR_WARNINGS})
