# Every external dependency, found once, as a proper CMake target.
# The Debian packages that provide them are listed in the top-level Makefile
# (`make deps`); keep the two lists in step.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)        # Eigen3::Eigen
find_package(Ceres 2.0 REQUIRED)                   # Ceres::ceres (Jet)
find_package(WalkoptCHOLMOD REQUIRED)              # walkopt::cholmod
find_package(yaml-cpp REQUIRED)                    # yaml-cpp
find_package(CLI11 REQUIRED CONFIG)                # CLI11::CLI11
find_package(Threads REQUIRED)

# IPOPT is optional: it is the peer solver for comparisons. ON when found.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
option(WALKOPT_WITH_IPOPT "Build the IPOPT backend (solver.backend: ipopt)"
       ${IPOPT_FOUND})
if(WALKOPT_WITH_IPOPT AND NOT IPOPT_FOUND)
  message(FATAL_ERROR "WALKOPT_WITH_IPOPT=ON but pkg-config finds no 'ipopt' "
                      "(Debian: apt-get install coinor-libipopt-dev)")
endif()
message(STATUS "walkopt: IPOPT backend ${WALKOPT_WITH_IPOPT}")

if(WALKOPT_BUILD_TESTS)
  find_package(GTest REQUIRED)                     # GTest::gtest_main
endif()
if(WALKOPT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                 # benchmark::benchmark
endif()
