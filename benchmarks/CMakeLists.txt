# Google Benchmark programs, built by the normal build, run by
# benchmarks/run.sh (see benchmarks/README.md). No timing is asserted anywhere.
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
file(GLOB DUALPEG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${DUALPEG_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE dualpeg benchmark::benchmark Threads::Threads fmt::fmt)
  if(TARGET dualpeg_verify)
    target_link_libraries(${name} PRIVATE dualpeg_verify)
  endif()
endforeach()
