add_executable(tables_bench tables_bench.cpp)
target_link_libraries(tables_bench PRIVATE pendular_tables)
target_compile_options(tables_bench PRIVATE ${PENDULAR_WARNINGS})
