cmake_minimum_required(VERSION 3.25)
project(antiswing VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable of the project lands in <build>/bin (deploy scripts run them from there).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ANTISWING_WITH_DDS "Build the DDS bus, nodes and integration tests" ON)
option(ANTISWING_WERROR "Treat warnings as errors (CI)" OFF)
option(ANTISWING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANTISWING_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AntiswingDefaults)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(ANTISWING_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(ANTISWING_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_package(CycloneDDS REQUIRED)
endif()

enable_testing()
include(GoogleTest)

# Where the repository's config/ lives, for tests and tools run from the build tree.
set(ANTISWING_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(ANTISWING_WITH_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(components)
add_subdirectory(tests)
include(Lint)
