# A program of your own on the installed hps:
#   cmake -S examples -B build-arm -DCMAKE_PREFIX_PATH=<hps prefix>
#   cmake --build build-arm && build-arm/arm_hps run examples/arm_joint.toml
cmake_minimum_required(VERSION 3.25)
project(arm_hps LANGUAGES CXX)

find_package(hps 0.1 REQUIRED)

add_executable(arm_hps main.cpp)
target_link_libraries(arm_hps PRIVATE hps::cli hps::models)
