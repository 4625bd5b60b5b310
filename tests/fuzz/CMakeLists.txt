# libFuzzer target for the study-config loader (`make fuzz`). Needs clang.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WALKOPT_FUZZ needs clang++ (libFuzzer): "
                      "configure with CXX=clang++")
endif()
add_executable(config_fuzzer config_fuzzer.cc)
target_compile_options(config_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(config_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_include_directories(config_fuzzer PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(config_fuzzer PRIVATE walkopt yaml-cpp)
