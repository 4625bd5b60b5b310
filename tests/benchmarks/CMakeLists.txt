# Google Benchmark programs (`make bench`); not run by ctest.
add_executable(walkopt_benchmarks walkopt_benchmarks.cc)
target_include_directories(walkopt_benchmarks PRIVATE "${PROJECT_SOURCE_DIR}/src")
# The node benchmarks instantiate the library's functors: compiled alike.
target_compile_options(walkopt_benchmarks PRIVATE ${WALKOPT_INLINING_OPTIONS})
target_link_libraries(walkopt_benchmarks PRIVATE walkopt benchmark::benchmark)
set_target_properties(walkopt_benchmarks PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
