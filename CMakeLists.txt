cmake_minimum_required(VERSION 3.22)
project(levyswarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LEVYSWARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LEVYSWARM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(LEVYSWARM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; bench/fuzz.sh)" OFF)

# The levyswarm Python module links the same static libraries as the executables. Position-
# independent code lets GCC assume any global function may be interposed, which stops inlining
# across them; nothing here is interposed (the embedded run was 2.5% slower without this).
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)

# Every executable lands in one folder so that the launcher finds its siblings.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LevyswarmWarnings)

# Every dependency comes from a Debian package (README, "Dependencies").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake has relative include paths; bullet.pc is correct (FASTDDS-NOTES 8).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
# DDS-Security keystores: signatures checked before Fast DDS reads them (bus/).
find_package(OpenSSL REQUIRED)
# The Python module and Python brains (agents/python, deploy/python): Debian's pybind11 and
# the Debian interpreter (/usr/bin/python3, whose numpy and matplotlib are Debian's), not
# whichever python3 is first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed)
find_package(pybind11 2.10 CONFIG REQUIRED)
# The levyswarm package: PYTHONPATH=build/python (docs/python.md).
set(LEVYSWARM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)

add_subdirectory(idl)
add_subdirectory(bus)
add_subdirectory(agents)
add_subdirectory(agents/python)
add_subdirectory(world)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(process)
add_subdirectory(experiment)
add_subdirectory(deploy)
add_subdirectory(deploy/python)
# The processes on the bus, each beside the pure library it hosts.
add_subdirectory(world/node)
add_subdirectory(world/beacon/node)
add_subdirectory(agents/node)
add_subdirectory(record)
add_subdirectory(view)
add_subdirectory(hw_bridge)
if(LEVYSWARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(LEVYSWARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(tests/fuzz)
