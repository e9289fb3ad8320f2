# The model and its solvers. Every lib/src/*.cpp is part of the library.
file(GLOB DUALPEG_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dualpeg ${DUALPEG_LIB_SOURCES})
target_include_directories(dualpeg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dualpeg PUBLIC Eigen3::Eigen PRIVATE fmt::fmt PkgConfig::IPOPT ${NLOPT_LIBRARIES})
