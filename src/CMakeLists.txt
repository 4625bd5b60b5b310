# The library: every src/*.cc file. Backends (CHOLMOD, yaml-cpp, IPOPT) are
# PRIVATE dependencies, so they never reach a user's include path.
file(GLOB WALKOPT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
if(WALKOPT_WITH_IPOPT)
  file(GLOB WALKOPT_IPOPT_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/ipopt/*.cc")
  list(APPEND WALKOPT_SOURCES ${WALKOPT_IPOPT_SOURCES})
endif()

add_library(walkopt SHARED ${WALKOPT_SOURCES})
add_library(walkopt::walkopt ALIAS walkopt)
target_include_directories(walkopt
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(walkopt PUBLIC cxx_std_17)
target_compile_options(walkopt PRIVATE -Wall -Wextra ${WALKOPT_INLINING_OPTIONS})
# The library calls its own copies of the Jet operators it instantiates: a
# program that instantiates the same templates (Jet functors of its own)
# would otherwise interpose its copies, compiled as that program was
# (without the inlining limits of ../CMakeLists.txt, say).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(walkopt PRIVATE -Wl,-Bsymbolic-functions)
endif()
target_link_libraries(walkopt
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE walkopt::cholmod yaml-cpp Threads::Threads)
if(WALKOPT_WITH_IPOPT)
  target_link_libraries(walkopt PRIVATE PkgConfig::IPOPT)
  target_compile_definitions(walkopt PRIVATE WALKOPT_WITH_IPOPT=1)
endif()
set_target_properties(walkopt PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")

configure_file("${PROJECT_SOURCE_DIR}/include/walkopt/version.h.in"
               "${PROJECT_BINARY_DIR}/include/walkopt/version.h" @ONLY)

# The command-line tool.
file(GLOB WALKOPT_CLI_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc")
if(WALKOPT_CLI_SOURCES)
  add_executable(walkopt_cli ${WALKOPT_CLI_SOURCES})
  set_target_properties(walkopt_cli PROPERTIES OUTPUT_NAME walkopt)
  target_include_directories(walkopt_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(walkopt_cli PRIVATE -Wall -Wextra)
  target_link_libraries(walkopt_cli PRIVATE walkopt CLI11::CLI11 yaml-cpp
                                            Threads::Threads)
endif()
