# Every tests/*_test.cc is one GoogleTest program; its tests are discovered
# and registered with CTest one by one.
include(GoogleTest)

file(GLOB WALKOPT_TEST_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
foreach(source ${WALKOPT_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/src"
                                             "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_libraries(${name} PRIVATE walkopt GTest::gtest_main
                                        walkopt::cholmod yaml-cpp)
  if(WALKOPT_WITH_IPOPT)
    target_compile_definitions(${name} PRIVATE WALKOPT_WITH_IPOPT=1)
  endif()
  set_target_properties(${name} PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}/tests"
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "WALKOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

# The CLI tests drive the real binary.
if(TARGET cli_test AND TARGET walkopt_cli)
  target_compile_definitions(cli_test PRIVATE
                             WALKOPT_CLI_PATH="$<TARGET_FILE:walkopt_cli>")
  add_dependencies(cli_test walkopt_cli)
endif()

# A user's view of the installed package: install into a scratch prefix,
# then configure, build and run a tiny project that does
# find_package(walkopt REQUIRED) and links walkopt::walkopt.
if(WALKOPT_SANITIZE)
  # A sanitized libwalkopt needs the sanitizer runtime in the executable.
  set(WALKOPT_DOWNSTREAM_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME downstream_find_package
  COMMAND ${CMAKE_COMMAND}
    "-DDOWNSTREAM_CXX_FLAGS=${WALKOPT_DOWNSTREAM_FLAGS}"
    -DWALKOPT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DDOWNSTREAM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream.cmake)
set_tests_properties(downstream_find_package PROPERTIES TIMEOUT 900)

if(WALKOPT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
