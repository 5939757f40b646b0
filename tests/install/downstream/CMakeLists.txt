# A tiny project that uses an installed Pendular: find_package, one bridge solve, one validator call.
cmake_minimum_required(VERSION 3.25)
project(pendular_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Pendular 0.1 REQUIRED COMPONENTS bridge experiments)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE pendular::bridge pendular::experiments)
