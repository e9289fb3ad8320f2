# verify: the derivation checker (issue 3). GiNaC judges derivations/*.toml
# against lib's contact model; the CLI's `verify` and `derive` use it.
file(GLOB DUALPEG_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dualpeg_verify STATIC ${DUALPEG_VERIFY_SOURCES})
target_include_directories(dualpeg_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dualpeg_verify PUBLIC dualpeg PkgConfig::GINAC
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
