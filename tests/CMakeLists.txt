# Catch2 2.13 tests. Each folder under tests/ is one test program; tests/main.cpp
# holds CATCH_CONFIG_MAIN. ctest runs every TEST_CASE (catch_discover_tests).
find_package(Catch2 REQUIRED)
include(Catch)

add_library(dualpeg_catch_main OBJECT main.cpp)
target_link_libraries(dualpeg_catch_main PUBLIC Catch2::Catch2)

function(dualpeg_test_program name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} $<TARGET_OBJECTS:dualpeg_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARGN})
  target_compile_definitions(${name} PRIVATE
    DUALPEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DUALPEG_CLI="$<TARGET_FILE:dualpeg_cli>")
  if(NOT folder STREQUAL "core")  # the other programs also run the dualpeg command
    add_dependencies(${name} dualpeg_cli)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${folder}: ")
endfunction()

dualpeg_test_program(test_core core dualpeg fmt::fmt)
dualpeg_test_program(test_cli cli dualpeg dualpeg_cli_support fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET dualpeg_verify)
  dualpeg_test_program(test_verify verify dualpeg dualpeg_verify fmt::fmt nlohmann_json::nlohmann_json)
endif()
dualpeg_test_program(test_envelope envelope dualpeg fmt::fmt nlohmann_json::nlohmann_json)
dualpeg_test_program(test_wedging wedging dualpeg fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET dualpeg_verify)
  dualpeg_test_program(test_states states dualpeg dualpeg_verify fmt::fmt nlohmann_json::nlohmann_json)
endif()
dualpeg_test_program(test_tolerance tolerance dualpeg dualpeg_cli_support fmt::fmt nlohmann_json::nlohmann_json)
# dualpeg.tolerance on a Dask LocalCluster (python/dualpeg/tolerance.py drives the command).
# Debian's interpreter, where scripts/setup.sh installs python3-distributed.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "tolerance: dask LocalCluster of 2 workers equals one run"
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tolerance/test_dask.py)
  set_tests_properties("tolerance: dask LocalCluster of 2 workers equals one run" PROPERTIES
    ENVIRONMENT "DUALPEG_CLI=$<TARGET_FILE:dualpeg_cli>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python;DUALPEG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endif()
