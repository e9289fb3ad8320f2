# io: the file formats, JSON builders and reports that the command line and the
# Python module share (docs/design.md "Layers"): the geometry file, the
# tolerance study file, its partial results and report, the wrench CSV reader,
# the JSON of states, wedging, insertion runs and designs, and the capped reader of input
# files. Exported as dualpeg::io. Over the model, the solvers and the checker
# (wedge_run reads a contact set with verify's reader); never over CLI11 or cli/.
# Public headers include nlohmann/json; toml++ is private, but a consumer links
# it (Debian's is a shared library, not header-only): dualpegConfig.cmake finds it.
set(DUALPEG_IO_SOURCES
  src/design_json.cpp src/files.cpp src/geometry_file.cpp src/insertion_json.cpp src/json.cpp src/parts_file.cpp src/row_diagram_run.cpp src/states_run.cpp
  src/tolerance_run.cpp src/tolerance_row_study.cpp src/tolerance_study.cpp src/wedge_run.cpp src/wedging_report.cpp src/wrench_csv.cpp)
add_library(dualpeg_io STATIC ${DUALPEG_IO_SOURCES})
add_library(dualpeg::io ALIAS dualpeg_io)
target_include_directories(dualpeg_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dualpeg_io PUBLIC dualpeg_model dualpeg_solvers dualpeg_verify nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
# PIC: it also links into the Python module.
set_target_properties(dualpeg_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)

install(TARGETS dualpeg_io EXPORT dualpegTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/dualpeg/io
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualpeg FILES_MATCHING PATTERN "*.hpp")
