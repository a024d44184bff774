# Standalone project for the NatNet libFuzzer target (clang++ only), configured and run by the
# CTest test natnet_fuzz through run_fuzz.sh. Not part of the main build.
cmake_minimum_required(VERSION 3.20)
project(antiswing_natnet_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 REQUIRED NO_MODULE)
add_executable(natnet_fuzz natnet_fuzz.cpp ../src/natnet.cpp)
target_include_directories(natnet_fuzz PRIVATE ../include)
target_link_libraries(natnet_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(natnet_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(natnet_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
