# verify: the derivation checker (issue 3). GiNaC judges derivations/*.toml
# against lib's contact model; the CLI's `verify` and `derive` use it.
# Exported as dualpeg::verify. Its public headers include GiNaC (expr.hpp) and
# nlohmann/json (report.hpp), so both are public dependencies; toml++ is
# header-only and private (BUILD_INTERFACE: not needed by consumers).
# src/judge/ holds the checker's judges, one file per step kind (judge.hpp).
file(GLOB DUALPEG_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/judge/*.cpp)
add_library(dualpeg_verify STATIC ${DUALPEG_VERIFY_SOURCES})
add_library(dualpeg::verify ALIAS dualpeg_verify)
target_include_directories(dualpeg_verify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dualpeg_verify PUBLIC dualpeg_model PkgConfig::GINAC nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt $<BUILD_INTERFACE:tomlplusplus::tomlplusplus>)
set_target_properties(dualpeg_verify PROPERTIES EXPORT_NAME verify POSITION_INDEPENDENT_CODE ON)

install(TARGETS dualpeg_verify EXPORT dualpegTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/dualpeg/verify
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualpeg FILES_MATCHING PATTERN "*.hpp")
