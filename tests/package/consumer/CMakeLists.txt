# A project outside hps that uses the installed package: find_package(hps)
# must give hps::engine (and hps::models) with every dependency found.
cmake_minimum_required(VERSION 3.25)
project(hps_consumer LANGUAGES CXX)
find_package(hps REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hps::engine hps::models)
