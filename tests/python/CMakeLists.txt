# pytest over the Python module (python/): one ctest test per tests/python/test_*.py,
# run with Debian's interpreter on build/python, the built `dualpeg` command in
# DUALPEG_CLI (the tests compare the module with the CLI's JSON).
file(GLOB DUALPEG_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${DUALPEG_PYTESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME "python: ${name}"
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("python: ${name}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DUALPEG_CLI=$<TARGET_FILE:dualpeg_cli>;DUALPEG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endforeach()
