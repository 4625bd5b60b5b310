# Installs walkopt from WALKOPT_BINARY_DIR into a scratch prefix, then builds
# and runs the downstream project in DOWNSTREAM_SOURCE_DIR against it, the
# way a user would. Run with `cmake -P`.
set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "downstream step failed (${rc}): ${ARGN}")
  endif()
endfunction()

run_step(${CMAKE_COMMAND} --install "${WALKOPT_BINARY_DIR}" --prefix "${prefix}")
run_step(${CMAKE_COMMAND} -S "${DOWNSTREAM_SOURCE_DIR}" -B "${build}"
         -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
         "-DCMAKE_CXX_FLAGS=${DOWNSTREAM_CXX_FLAGS}"
         -DCMAKE_PREFIX_PATH=${prefix})
run_step(${CMAKE_COMMAND} --build "${build}")
run_step("${build}/downstream")
