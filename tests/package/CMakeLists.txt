# The CMake package end to end: install, move the prefix, build a consumer with
# find_package(dualpeg), run it and the installed command (install_and_consume.cmake).
# Only a Release build is checked for build-time paths in the binary (debug
# information legitimately names the sources).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(check_paths ON)
else()
  set(check_paths OFF)
endif()
# Under the sanitizers the installed static libraries need the sanitizer
# runtime at the consumer's link too.
set(consumer_link_flags "")
if(DUALPEG_SANITIZE)
  set(consumer_link_flags "-fsanitize=address,undefined")
endif()
# With the Python module: also import it from the moved prefix.
set(python_args "")
if(DUALPEG_PYTHON AND NOT IS_ABSOLUTE ${DUALPEG_PYTHON_INSTALL_DIR})
  set(python_args "-DPYTHON=${Python3_EXECUTABLE}" "-DPYTHON_DIR=${DUALPEG_PYTHON_INSTALL_DIR}")
endif()
add_test(NAME "package: install, relocate, find_package consumer"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work "-DGENERATOR=${CMAKE_GENERATOR}"
          -DCHECK_NO_SOURCE_PATH=${check_paths} "-DCONSUMER_LINK_FLAGS=${consumer_link_flags}"
          "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" ${python_args} -DMAN_PAGES=${DUALPEG_DOCS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties("package: install, relocate, find_package consumer" PROPERTIES TIMEOUT 300)
