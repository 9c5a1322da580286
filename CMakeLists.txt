cmake_minimum_required(VERSION 3.25)
project(swarm_dvf VERSION 0.1.0 LANGUAGES C CXX)

option(SWARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWARM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(SWARM_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang; bench/fuzz.sh)" OFF)
set(SWARM_SANITIZE "" CACHE STRING "Sanitizers to build with, as for -fsanitize= (address,undefined or thread); empty: none")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# One interface target carries the warning flags (and sanitizers) for every target.
add_library(swarm_warnings INTERFACE)
add_library(swarm::warnings ALIAS swarm_warnings)
# GCC 12's -Wrestrict misfires on `"literal" + std::string` (GCC bug 105329), so it is off.
target_compile_options(swarm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# In GCC's optimised build (every program and test; bench/fuzz.sh's clang tree only fuzzes) warnings are
# errors: the tree builds clean, and a new warning fails the build instead of hiding in the quiet build's
# log. Not in the sanitizer trees: at -O1 under the sanitizers GCC 12 says std::regex's own std::function
# members "may be used uninitialized".
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT SWARM_SANITIZE)
  target_compile_options(swarm_warnings INTERFACE -Werror)
endif()
if(SWARM_SANITIZE)
  # -fno-sanitize-recover: a finding fails the test that made it instead of scrolling past.
  target_compile_options(swarm_warnings INTERFACE -fsanitize=${SWARM_SANITIZE} -fno-sanitize-recover=all
                                                  -fno-omit-frame-pointer)
  target_link_options(swarm_warnings INTERFACE -fsanitize=${SWARM_SANITIZE})
  # AddressSanitizer at -O1, as its documentation advises: instrumented code at -O3 took twice as long to
  # compile (agent_app.cpp: 50 s against 26 s under address,undefined). Not ThreadSanitizer: at -O1 it
  # reported libfastrtps's own locking (tests/sanitizers/tsan.supp) in every DDS process, which it does
  # not at -O3.
  if(NOT SWARM_SANITIZE MATCHES "thread")
    set(CMAKE_C_FLAGS_RELEASE "-O1 -DNDEBUG")
    set(CMAKE_CXX_FLAGS_RELEASE "-O1 -DNDEBUG")
  endif()
endif()

# Where the built-in maps and scenarios live; the CLI falls back to it when no path is given.
set(SWARM_DATA_DIR "${PROJECT_SOURCE_DIR}" CACHE PATH "Folder holding maps/ and scenarios/")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(agent)
add_subdirectory(world)
add_subdirectory(monitor)
add_subdirectory(netlab)
add_subdirectory(launch)
add_subdirectory(bench)
add_subdirectory(cli)

if(SWARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SWARM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
