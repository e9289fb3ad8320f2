# tests/package: install dualpeg into a temporary prefix, move the prefix
# elsewhere (relocatability), then build and run a small consumer project with
# find_package(dualpeg CONFIG REQUIRED) against the moved prefix and run the
# installed `dualpeg` from there. Run by ctest as
#   cmake -DBUILD_DIR=… -DSOURCE_DIR=… -DWORK_DIR=… -DGENERATOR=… -DCHECK_NO_SOURCE_PATH=ON|OFF
#         -DCONSUMER_LINK_FLAGS=… -DCXX_COMPILER=… [-DPYTHON=… -DPYTHON_DIR=…] -P install_and_consume.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CHECK_NO_SOURCE_PATH)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_and_consume.cmake: -D${var}=… missing")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARGN})
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(first ${WORK_DIR}/prefix-installed)
set(moved ${WORK_DIR}/elsewhere/prefix-moved)
file(MAKE_DIRECTORY ${WORK_DIR}/elsewhere)

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${first})
file(RENAME ${first} ${moved})  # the install must not remember where it was put
foreach(f bin/dualpeg lib/cmake/dualpeg/dualpegConfig.cmake lib/cmake/dualpeg/dualpegConfigVersion.cmake
          include/dualpeg/diagram.hpp include/dualpeg/verify/checker.hpp include/dualpeg/io/geometry_file.hpp
          share/dualpeg/derivations share/dualpeg/geometries)
  if(NOT EXISTS ${moved}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# The man pages (docs/man/, built when DUALPEG_DOCS is on), with no build path in them.
if(MAN_PAGES)
  foreach(page dualpeg dualpeg-insert dualpeg-tolerance)
    if(NOT EXISTS ${moved}/share/man/man1/${page}.1)
      message(FATAL_ERROR "not installed: share/man/man1/${page}.1")
    endif()
  endforeach()
  file(STRINGS ${moved}/share/man/man1/dualpeg-insert.1 paths REGEX "(${SOURCE_DIR}|${BUILD_DIR})")
  if(paths)
    message(FATAL_ERROR "the installed man page holds build-time paths: ${paths}")
  endif()
endif()

# No path of the source tree, the build tree or the first prefix in the binary.
if(CHECK_NO_SOURCE_PATH)
  file(STRINGS ${moved}/bin/dualpeg paths REGEX "(${SOURCE_DIR}|${BUILD_DIR}|prefix-installed)")
  if(paths)
    message(FATAL_ERROR "the installed dualpeg holds build-time paths: ${paths}")
  endif()
endif()

# The consumer project.
run(${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/consumer -B ${WORK_DIR}/consumer -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${moved} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_LINK_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
# (0, 10, 0): a pure push, X = Y = 0, inside every two-point region (|X| < 1/mu,
# the lines' intercepts ±… straddle 0); M = 1e4 at Fz = 10: Y = 1e4/(5·10) = 200,
# far above any line whose |intercept| is a few units: jams. Then the geometry
# text with r1 = 5, r2 = 4 read by dualpeg::io: r = (5 + 4)/2 = 4.5.
if(NOT out STREQUAL "slide\njam\nr 4.5\n")
  message(FATAL_ERROR "consumer printed '${out}', expected slide, jam, then r 4.5")
endif()

# The installed command finds its data relative to itself: `verify` reads
# share/dualpeg/derivations of the moved prefix (the environment override unset).
set(ENV{DUALPEG_DATA_DIR} "")
run(${moved}/bin/dualpeg verify --samples 10)
if(NOT out MATCHES "total: [0-9]+ steps")
  message(FATAL_ERROR "installed dualpeg verify printed: ${out}")
endif()
run(${moved}/bin/dualpeg classify --mode two-point-inner --wrench 1,10,3)
if(NOT out MATCHES "^slide")
  message(FATAL_ERROR "installed dualpeg classify printed: ${out}")
endif()
# The Python package of the moved prefix finds the moved data too.
if(DEFINED PYTHON)
  set(ENV{PYTHONPATH} ${moved}/${PYTHON_DIR})
  # (no ';' in the code: CMake would split the argument there)
  run(${PYTHON} -c "d = __import__('dualpeg')\nprint(d.data_dir(), len(d.verify(samples=5)))")
  if(NOT out MATCHES "^${moved}/share/dualpeg [0-9]+\n$")
    message(FATAL_ERROR "the installed Python package printed: ${out}")
  endif()
endif()
message(STATUS "installed to a moved prefix, consumer and command ran: ${moved}")
