# The generator of examples/data. `cmake --build BUILD --target liespline_examples` rewrites the
# shipped files; they are committed so that users need no build to try the tool.
add_executable(generate_example_splines generate_example_splines.cpp)
target_link_libraries(generate_example_splines PRIVATE liespline::io)
add_custom_target(liespline_examples
  COMMAND generate_example_splines ${CMAKE_CURRENT_SOURCE_DIR}/data
  COMMENT "Writing the example splines to examples/data")
