cmake_minimum_required(VERSION 3.25)
project(lmp_add_subdirectory_consumer LANGUAGES CXX)
add_subdirectory(${LMP_SOURCE_DIR} lmp)   # lmp is not top level: no tests, tools or installs
add_executable(lmp_consumer ../consumer.cpp)
target_link_libraries(lmp_consumer PRIVATE lmp::lmp)
