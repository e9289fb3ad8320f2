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
dualpeg_test_program(test_cli cli dualpeg dualpeg_io dualpeg_cli_support fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET dualpeg_verify)
  dualpeg_test_program(test_verify verify dualpeg dualpeg_verify fmt::fmt nlohmann_json::nlohmann_json)
endif()
dualpeg_test_program(test_envelope envelope dualpeg fmt::fmt nlohmann_json::nlohmann_json)
dualpeg_test_program(test_wedging wedging dualpeg fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET dualpeg_verify)
  dualpeg_test_program(test_states states dualpeg dualpeg_verify fmt::fmt nlohmann_json::nlohmann_json)
endif()
dualpeg_test_program(test_insertion insertion dualpeg fmt::fmt nlohmann_json::nlohmann_json)
dualpeg_test_program(test_sensor sensor dualpeg_model fmt::fmt)
dualpeg_test_program(test_classifier classifier dualpeg fmt::fmt)

dualpeg_test_program(test_tolerance tolerance dualpeg dualpeg_io fmt::fmt nlohmann_json::nlohmann_json)

# The hostile-input probe (tests/cli/probe.py): some 700 runs of the command with
# bad numbers, paths, special files and files; every one must be a clean refusal
# or a valid run (in the sanitizer build too, where it also finds memory errors:
# there every third case, as each run is several times slower).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(probe_every "--every=1")
  if(DUALPEG_SANITIZE)
    set(probe_every "--every=3")
  endif()
  add_test(NAME "cli: hostile-input probe"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/probe.py $<TARGET_FILE:dualpeg_cli> ${probe_every})
  set_tests_properties("cli: hostile-input probe" PROPERTIES TIMEOUT 1200)
endif()

# The examples of the README, the guide (docs/) and the Python docstrings, run
# as written (tests/docs/examples.py states the rules): each command a page
# shows exits 0 and prints what the page shows. Not in the sanitizer build: the
# examples are about what is printed (the probe above covers memory errors
# there), and they need the Python module.
if(Python3_Interpreter_FOUND AND DUALPEG_PYTHON AND NOT DUALPEG_SANITIZE)
  add_test(NAME "docs: examples run as written"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/examples.py ${PROJECT_BINARY_DIR})
  set_tests_properties("docs: examples run as written" PROPERTIES TIMEOUT 2400)
  add_test(NAME "docs: one man page and one table row per subcommand"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/man_table.py $<TARGET_FILE:dualpeg_cli>)
  add_test(NAME "docs: the examples' rules"
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_examples.py)
endif()

# The site builds with no warning (a broken link or reference is one) and the
# man pages are there (docs/CMakeLists.txt; DUALPEG_DOCS is off in the
# sanitizer build).
if(DUALPEG_DOCS)
  add_test(NAME "docs: the site builds, warnings are errors"
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target docs)
  set_tests_properties("docs: the site builds, warnings are errors" PROPERTIES TIMEOUT 600
    RUN_SERIAL TRUE)
endif()

# The regression net (tests/golden/golden.py): every command's output on a fixed
# set of inputs, byte for byte as recorded in tests/golden/expected/ (timings
# taken out). A change of output is recorded with --update, on purpose.
if(Python3_Interpreter_FOUND AND NOT DUALPEG_SANITIZE)
  add_test(NAME "golden: every command's output as recorded"
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py ${PROJECT_BINARY_DIR})
  set_tests_properties("golden: every command's output as recorded" PROPERTIES TIMEOUT 1800)
endif()

add_subdirectory(package)  # install + find_package consumer (not a Catch2 program)
if(DUALPEG_PYTHON)
  add_subdirectory(python)  # pytest over the Python module (and dualpeg.tolerance on Dask)
endif()
