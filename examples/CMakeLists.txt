# Every examples/*.cc is a program in bin/ and a smoke test run without
# arguments from the repository root.
#
# The walking-step examples solve their cases in a few seconds in Release;
# under the sanitizers, where tests/walking_step_test.cc already solves a
# Table 1 case, they are left out to keep that run short.
set(WALKOPT_WALKING_EXAMPLES single_step table1)

file(GLOB WALKOPT_EXAMPLE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
foreach(source ${WALKOPT_EXAMPLE_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_libraries(${name} PRIVATE walkopt)
  if(NOT WALKOPT_BUILD_TESTS)
    continue()
  endif()
  if(name IN_LIST WALKOPT_WALKING_EXAMPLES AND WALKOPT_SANITIZE)
    continue()
  endif()
  add_test(NAME example_${name} COMMAND ${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_${name} PROPERTIES TIMEOUT 600)
endforeach()
