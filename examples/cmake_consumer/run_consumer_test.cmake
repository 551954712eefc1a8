# CTest driver of the find_package example: installs the liespline build tree to a fresh prefix,
# configures and builds examples/cmake_consumer against it, runs it, and checks that the package
# came from that prefix.
#   cmake -DLIESPLINE_BUILD_DIR=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... -DBUILD_TYPE=...
#         -DCXX_FLAGS=... -DLINKER_FLAGS=... -P run_consumer_test.cmake
foreach(variable LIESPLINE_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "run_consumer_test.cmake: -D${variable}=... is required")
  endif()
endforeach()

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${name} failed (${status}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
run_step("cmake --install" ${CMAKE_COMMAND} --install ${LIESPLINE_BUILD_DIR} --prefix ${prefix})
run_step("configure the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
         -DCMAKE_BUILD_TYPE=${BUILD_TYPE} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
         "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
string(FIND "${step_output}" "liespline_DIR: ${prefix}/" found)
if(found EQUAL -1)
  message(FATAL_ERROR "the consumer did not find liespline in ${prefix}:\n${step_output}")
endif()
run_step("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step("run the consumer" ${WORK_DIR}/build/liespline_consumer ${WORK_DIR}/rotation.json)
message(STATUS "${step_output}")
if(NOT step_output MATCHES "6 control points on \\[0, 300000000\\] ns" OR NOT step_output MATCHES "round trip exact")
  message(FATAL_ERROR "unexpected output of the consumer:\n${step_output}")
endif()

# The vision consumer exists when the installed package has liespline::vision.
if(EXISTS ${WORK_DIR}/build/liespline_vision_consumer)
  run_step("run the vision consumer" ${WORK_DIR}/build/liespline_vision_consumer)
  message(STATUS "${step_output}")
  if(NOT step_output MATCHES "144 of 144 corners detected")
    message(FATAL_ERROR "unexpected output of the vision consumer:\n${step_output}")
  endif()
elseif(EXPECT_VISION)
  message(FATAL_ERROR "the installed package has no liespline::vision, but the build has the vision layer")
endif()
