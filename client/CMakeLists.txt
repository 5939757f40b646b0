# client/: the thin CLI `pendular`. Parsing, one call per command, printing.

# The one result layout (CSV columns, JSON fields): the CLI and pendular-run both write through it.
add_library(pendular_result_layout STATIC result_layout.cpp)
target_include_directories(pendular_result_layout PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pendular_result_layout PUBLIC pendular_proto PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(pendular_result_layout PRIVATE ${PENDULAR_WARNINGS})

add_library(pendular_cli STATIC cli.cpp rpc.cpp output.cpp commands_info.cpp commands_bridge.cpp commands_table.cpp commands_jobs.cpp commands_store.cpp plot.cpp gnuplot.cpp plot_wet.cpp)
target_include_directories(pendular_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# zlib (crc32 to verify a backup) comes with libprotobuf-dev and libgrpc-dev.
find_package(ZLIB REQUIRED)
target_link_libraries(pendular_cli PUBLIC pendular_proto pendular_result_layout pendular_units CLI11::CLI11 ZLIB::ZLIB
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(pendular_cli PRIVATE ${PENDULAR_WARNINGS})

add_executable(pendular main.cpp)
target_link_libraries(pendular PRIVATE pendular_cli)
target_compile_options(pendular PRIVATE ${PENDULAR_WARNINGS})
set_target_properties(pendular PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
