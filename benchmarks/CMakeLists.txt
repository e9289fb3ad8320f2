# Google Benchmark programs, built by the normal build, run by
# benchmarks/run.sh (see benchmarks/README.md). No timing is asserted anywhere.
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
file(GLOB DUALPEG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${DUALPEG_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE dualpeg benchmark::benchmark Threads::Threads fmt::fmt)
  target_compile_definitions(${name} PRIVATE DUALPEG_DATA_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET dualpeg_verify)
    target_link_libraries(${name} PRIVATE dualpeg_verify)
  endif()
endforeach()

# The C++ side of the SymPy comparison (cold runs, verdicts, contact sites).
if(TARGET dualpeg_verify)
  find_package(nlohmann_json REQUIRED)
  add_executable(symbolic_check symbolic_check.cpp)
  target_link_libraries(symbolic_check PRIVATE dualpeg dualpeg_verify fmt::fmt
                                               nlohmann_json::nlohmann_json)
endif()
