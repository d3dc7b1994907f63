# A stand-alone project using the installed nanoplan package.
cmake_minimum_required(VERSION 3.20)
project(nanoplan_consumer LANGUAGES CXX)
find_package(nanoplan 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE nanoplan::nanoplan)

# Only the geometry kernel: C-space, exact safe-segment query, shortest paths.
add_executable(embed_geometry embed_geometry.cpp)
target_link_libraries(embed_geometry PRIVATE nanoplan::geometry)
