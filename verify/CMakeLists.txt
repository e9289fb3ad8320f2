# verify: the derivation checker (issue 3). GiNaC judges derivations/*.toml
# against lib's contact model; the CLI's `verify` and `derive` use it.
# Exported as dualpeg::verify. Its public headers include GiNaC (expr.hpp) and
# nlohmann/json (report.hpp), so both are public dependencies; toml++ is
# private, but a consumer links it (Debian's is a shared library, not
# header-only): dualpegConfig.cmake finds it.
# src/judge/ holds the checker's judges, one file per step kind (judge.hpp).
set(DUALPEG_VERIFY_SOURCES
  src/checker.cpp src/contact_set.cpp src/coverage.cpp src/derivation.cpp src/evaluate.cpp
  src/latex.cpp src/model.cpp src/numeric.cpp src/paper.cpp src/printer.cpp src/reader.cpp
  src/report.cpp src/slip_search.cpp src/symbols.cpp src/text_file.cpp src/transcription.cpp
  src/judge/approximation.cpp src/judge/arms.cpp src/judge/claim.cpp src/judge/common.cpp
  src/judge/consequence.cpp src/judge/context.cpp src/judge/convention.cpp src/judge/definition.cpp
  src/judge/gap.cpp src/judge/row.cpp src/judge/sampled_claim.cpp src/judge/section.cpp)
add_library(dualpeg_verify STATIC ${DUALPEG_VERIFY_SOURCES})
add_library(dualpeg::verify ALIAS dualpeg_verify)
target_include_directories(dualpeg_verify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dualpeg_verify PUBLIC dualpeg_model PkgConfig::GINAC nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
set_target_properties(dualpeg_verify PROPERTIES EXPORT_NAME verify POSITION_INDEPENDENT_CODE ON)

install(TARGETS dualpeg_verify EXPORT dualpegTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/dualpeg/verify
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualpeg FILES_MATCHING PATTERN "*.hpp")
