# server/: pendulard. It adapts RPCs to core/ and to the store; store.cpp
# owns every SQL statement.

configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/gen/version.h @ONLY)

# zlib (crc32 for row checksums) comes with libprotobuf-dev and libgrpc-dev.
find_package(ZLIB REQUIRED)
add_library(pendular_store STATIC store.cpp store_jobs.cpp store_recover.cpp store_samples.cpp)
target_include_directories(pendular_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pendular_store PRIVATE SQLite::SQLite3 ZLIB::ZLIB)
target_compile_options(pendular_store PRIVATE ${PENDULAR_WARNINGS})

# The spec and result conversions and core's one runner: pendulard and pendular-run link it.
add_library(pendular_runner STATIC experiment_spec.cpp run_convert.cpp spec_packing.cpp vtk_output.cpp)
target_include_directories(pendular_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pendular_runner PUBLIC pendular_proto pendular_experiments PRIVATE ZLIB::ZLIB)
target_compile_options(pendular_runner PRIVATE ${PENDULAR_WARNINGS})

add_library(pendular_services STATIC server_service.cpp bridge_service.cpp bridge_convert.cpp table_cache.cpp table_service.cpp job_queue.cpp slurm_executor.cpp subprocess.cpp auth.cpp experiment_service.cpp logging.cpp daemon_lock.cpp store_state.cpp store_startup.cpp store_status.cpp store_service.cpp watch_hub.cpp job_vtk_files.cpp result_files_service.cpp sample_store_cache.cpp)
target_include_directories(pendular_services PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(pendular_services PUBLIC pendular_runner pendular_proto pendular_store pendular_bridge pendular_tables pendular_experiments spdlog::spdlog ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_compile_options(pendular_services PRIVATE ${PENDULAR_WARNINGS})

add_executable(pendulard main.cpp)
target_link_libraries(pendulard PRIVATE pendular_services gRPC::grpc++_reflection CLI11::CLI11 Threads::Threads)
target_compile_options(pendulard PRIVATE ${PENDULAR_WARNINGS})
set_target_properties(pendulard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
