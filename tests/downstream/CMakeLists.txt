# A minimal project that uses an installed walkopt, as a user's would.
cmake_minimum_required(VERSION 3.16)
project(walkopt_downstream LANGUAGES CXX)
find_package(walkopt REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE walkopt::walkopt)
