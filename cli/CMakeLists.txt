# The `dualpeg` command, over dualpeg::io (the file formats, JSON and reports it
# shares with the Python module). cli/support/ holds what every subcommand
# shares (options, outputs, plots); each cli/cmd_*.cpp registers one
# subcommand with DUALPEG_COMMAND (support/command.hpp), so adding a subcommand
# is adding a file and its name to DUALPEG_CLI_SOURCES.
set(DUALPEG_CLI_SUPPORT
  support/command.cpp support/data_dir.cpp support/options.cpp support/output.cpp
  support/parts_mode.cpp support/plot.cpp support/sensor_csv.cpp)
add_library(dualpeg_cli_support STATIC ${DUALPEG_CLI_SUPPORT})
target_include_directories(dualpeg_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dualpeg_cli_support PUBLIC dualpeg_io CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json)
# support/data_dir.cpp: the data directory relative to the executable's.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS DUALPEG_DATA_FROM_BIN="${DUALPEG_DATA_FROM_BIN}")

set(DUALPEG_CLI_SOURCES
  cmd_classify.cpp cmd_derive.cpp cmd_design.cpp cmd_diagram.cpp cmd_envelope.cpp cmd_insert.cpp
  cmd_states.cpp cmd_tolerance.cpp cmd_verify.cpp cmd_wedge.cpp insertion_options.cpp main.cpp)
add_executable(dualpeg_cli ${DUALPEG_CLI_SOURCES})
set_target_properties(dualpeg_cli PROPERTIES OUTPUT_NAME dualpeg)
target_compile_definitions(dualpeg_cli PRIVATE DUALPEG_VERSION="${PROJECT_VERSION}")  # --version
target_link_libraries(dualpeg_cli PRIVATE dualpeg_cli_support dualpeg_verify)
install(TARGETS dualpeg_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
