add_library(dualpeg
  src/geometry.cpp
  src/contacts.cpp
  src/equilibrium.cpp
  src/diagram.cpp
  src/paper.cpp
)
target_include_directories(dualpeg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dualpeg PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
