# Every examples/*.cc is a program in bin/ and a smoke test: it must run
# without arguments and exit 0. Examples that need arguments or long runs
# take them from WALKOPT_EXAMPLE_ARGS_<name> below.
file(GLOB WALKOPT_EXAMPLE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
foreach(source ${WALKOPT_EXAMPLE_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_libraries(${name} PRIVATE walkopt)
  if(WALKOPT_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND ${name} ${WALKOPT_EXAMPLE_ARGS_${name}}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(example_${name} PROPERTIES TIMEOUT 600)
  endif()
endforeach()
