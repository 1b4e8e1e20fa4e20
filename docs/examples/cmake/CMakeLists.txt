# A CMake project using a generated model: find_package, then link the imported target.
#   cmake -S docs/examples/cmake -B build -DCMAKE_PREFIX_PATH=/path/to/arm7-model
#   cmake --build build && ./build/gravity 0.1 0.2 0.3 0.4 0.5 0.6 0.7
cmake_minimum_required(VERSION 3.16)
project(arm7_gravity LANGUAGES CXX)

find_package(arm7_model 0.1 REQUIRED)

add_executable(gravity main.cpp)
target_compile_features(gravity PRIVATE cxx_std_17)
target_link_libraries(gravity PRIVATE arm7_model::arm7_model)
