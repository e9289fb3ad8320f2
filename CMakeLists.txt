cmake_minimum_required(VERSION 3.25)
project(dualpeg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(DUALPEG_BUILD_TESTS "Build the Catch2 tests" ON)
option(DUALPEG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DUALPEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DUALPEG_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# DUALPEG_PYTHON (the pybind11 module in python/) is declared below, once we
# know whether Python 3 and pybind11 are there.

if(DUALPEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DUALPEG_FUZZ)
  # Coverage for libFuzzer everywhere; the fuzz targets link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

# Install layout (bin/, lib/, include/, share/dualpeg/) and the data the
# programs read at run time, found relative to the executable (cli/support/
# data_dir.hpp): share/dualpeg/{derivations,geometries}. In the build tree the
# same relative path leads to build/share/dualpeg, whose entries are symbolic
# links to the source folders, so no source path is compiled into a binary.
include(GNUInstallDirs)
set(DUALPEG_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/dualpeg)
set(DUALPEG_DATA_ITEMS derivations geometries)
file(RELATIVE_PATH DUALPEG_DATA_FROM_BIN ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${DUALPEG_DATA_INSTALL_DIR})
set(DUALPEG_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/${DUALPEG_DATA_INSTALL_DIR})
file(MAKE_DIRECTORY ${DUALPEG_BUILD_DATA_DIR})
foreach(item ${DUALPEG_DATA_ITEMS})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${item} ${DUALPEG_BUILD_DATA_DIR}/${item} SYMBOLIC)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${item} DESTINATION ${DUALPEG_DATA_INSTALL_DIR})
endforeach()

add_subdirectory(lib)
add_subdirectory(verify)
add_subdirectory(io)
add_subdirectory(cli)
include(cmake/package.cmake)  # dualpegConfig.cmake, version file, export

# Python bindings: on by default when Python 3 (interpreter + headers) and
# pybind11 are found. The interpreter is Debian's /usr/bin/python3 when it
# exists — scripts/setup.sh installs numpy, pytest and pybind11 for it — unless
# Python3_EXECUTABLE is given.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(DUALPEG_PYTHON_DEFAULT ON)
else()
  set(DUALPEG_PYTHON_DEFAULT OFF)
endif()
option(DUALPEG_PYTHON "Build the Python module (python/)" ${DUALPEG_PYTHON_DEFAULT})
if(DUALPEG_PYTHON)
  add_subdirectory(python)
endif()

# The documentation (docs/CMakeLists.txt): the site (target `docs`) and the man
# pages. On by default when Sphinx (with MyST, furo, Breathe) and Doxygen are
# there (scripts/setup.sh installs them) and the Python module is built (the
# Python API is read from it); off in the sanitizer build.
find_package(Doxygen QUIET)
set(DUALPEG_DOCS_DEFAULT OFF)
set(docs_missing "")
if(NOT DUALPEG_PYTHON)
  set(docs_missing "the Python module (DUALPEG_PYTHON)")
elseif(NOT DOXYGEN_FOUND)
  set(docs_missing "Doxygen")
endif()
if(NOT docs_missing AND NOT DUALPEG_SANITIZE)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sphinx, myst_parser, furo, breathe"
                  RESULT_VARIABLE sphinx_missing OUTPUT_QUIET ERROR_QUIET)
  if(sphinx_missing EQUAL 0)
    set(DUALPEG_DOCS_DEFAULT ON)
  else()
    set(docs_missing "Sphinx, MyST, furo or Breathe for ${Python3_EXECUTABLE}")
  endif()
endif()
# Off by default for want of a tool is said, not silent: the site's test and
# the man pages are then not built (scripts/setup.sh installs the tools).
if(docs_missing AND NOT DUALPEG_SANITIZE AND NOT DEFINED DUALPEG_DOCS)
  message(WARNING "DUALPEG_DOCS is off: ${docs_missing} not found, so the site, the man pages and "
                  "the test that builds them are left out (scripts/setup.sh installs what they need)")
endif()
option(DUALPEG_DOCS "Build the man pages and the site (target docs)" ${DUALPEG_DOCS_DEFAULT})
if(DUALPEG_DOCS)
  add_subdirectory(docs)
endif()

if(DUALPEG_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DUALPEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DUALPEG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
