cmake_minimum_required(VERSION 3.25)
project(fedem_consumer LANGUAGES CXX)
# The engines alone: find_package(fedem) needs only Eigen (and OpenMP).
find_package(fedem REQUIRED)
add_executable(fedem_consumer main.cpp)
target_link_libraries(fedem_consumer PRIVATE fedem::fedem)
# A case run through fedem::io (YAML case, HDF5 output), as docs/user_guide.md shows.
find_package(fedem REQUIRED COMPONENTS io)
add_executable(fedem_case_consumer run_case.cpp)
target_link_libraries(fedem_case_consumer PRIVATE fedem::io)
