cmake_minimum_required(VERSION 3.25)
project(pendular VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver and the DEM are useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The service layer (gRPC, SQLite) can be switched off to build and test core/ alone.
option(PENDULAR_BUILD_SERVICE "Build proto/, server/, client/ (needs gRPC)" ON)
# As a subproject (add_subdirectory, FetchContent) only the libraries and programs by default.
option(PENDULAR_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(PENDULAR_BUILD_BENCH "Build benchmark programs in bench/" ${PROJECT_IS_TOP_LEVEL})
# Which core parts to build (and test and bench); a developer working on one part can narrow it.
set(PENDULAR_CORE_PARTS "bridge;tables;dem;wet;experiments" CACHE STRING "core/ parts to build")

set(PENDULAR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)

# Git revision, baked into the daemon's ServerInfo.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE PENDULAR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PENDULAR_GIT_REVISION)
  set(PENDULAR_GIT_REVISION "unknown")
endif()
# Configure again when HEAD moves (a commit, a checkout), so that an incremental build does not
# report the revision it was first configured at.
execute_process(COMMAND git rev-parse --absolute-git-dir
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _pendular_git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git rev-parse --path-format=absolute --git-common-dir
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _pendular_git_common OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git rev-parse --symbolic-full-name HEAD
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _pendular_git_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
foreach(_f "${_pendular_git_dir}/HEAD" "${_pendular_git_common}/${_pendular_git_ref}" "${_pendular_git_common}/packed-refs")
  if(_pendular_git_dir AND EXISTS "${_f}" AND NOT IS_DIRECTORY "${_f}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_f}")
  endif()
endforeach()

add_subdirectory(core)
add_subdirectory(client/units)
# pendular-run is the in-process batch runner: core/ only, never gRPC (with the service build its
# `job` subcommand also links proto/ and server/'s spec and result conversions).
if(EXISTS ${PROJECT_SOURCE_DIR}/client/run/CMakeLists.txt AND "experiments" IN_LIST PENDULAR_CORE_PARTS)
  add_subdirectory(client/run)
endif()
if(PENDULAR_BUILD_SERVICE)
  # Imported targets are directory-scoped: find the service libraries here so
  # proto/, server/, client/ and tests/ all see them.
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  find_package(SQLite3 REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
endif()
# cmake --install: programs, core libraries, headers under include/pendular/, exported targets
# pendular::bridge, ::tables, ::dem, ::wet, ::io, ::experiments and PendularConfig.cmake.
include(cmake/PendularInstall.cmake)
if(PENDULAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PENDULAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
