cmake_minimum_required(VERSION 3.16)
project(walkopt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Optimal motion planning of walking with contact prediction")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WALKOPT_ASSERTIONS "Keep assert() and Eigen's checks in optimized builds" OFF)
option(WALKOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WALKOPT_BUILD_TESTS "Build the unit tests" ON)
option(WALKOPT_BUILD_EXAMPLES "Build the example programs" ON)
option(WALKOPT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(WALKOPT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# One set of flags for every target: mixing -march settings across objects
# breaks Eigen's alignment assumptions, so none is added here.
if(WALKOPT_ASSERTIONS)
  foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
    string(REGEX REPLACE "(^| )[-/]DNDEBUG( |$)" " " CMAKE_CXX_FLAGS_${cfg}
           "${CMAKE_CXX_FLAGS_${cfg}}")
  endforeach()
endif()
# The nested Jets of the Hessian are chains of small inline operators over
# 16-double vectors. At GCC's default limits on how much inlining may grow a
# translation unit and a function, inlining stops halfway through the node
# functors and leaves out-of-line copies and sums of those vectors; raised,
# the Hessian takes 2.8 x less time, with the same arithmetic
# (docs/performance.md, "Derivative evaluation, fourth change").
# Used by the library and by the benchmarks of its node functors; the ABI
# does not depend on them.
set(WALKOPT_INLINING_OPTIONS
    $<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=1000>
    $<$<CXX_COMPILER_ID:GNU>:--param=large-function-growth=400>)
if(WALKOPT_FUZZ)
  # Coverage instrumentation and sanitizers over the library it exercises.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(WALKOPT_SANITIZE ON)
endif()
if(WALKOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

include(GNUInstallDirs)
include(WalkoptDependencies)

if(WALKOPT_BUILD_TESTS)
  enable_testing()  # before examples/, whose programs are smoke tests too
endif()

add_subdirectory(src)
if(WALKOPT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(WALKOPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(WALKOPT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(WalkoptInstall)
