# The libraries by layer (docs/design.md "Layers"), split by file name so that new
# sources land in the right one without editing this file:
#   dualpeg::model    every lib/src/*.cpp that is not a solver (geometry, contacts,
#                     statics, diagram, sensor, states, wedging …) — Eigen only
#   dualpeg::solvers  lib/src/{envelope,insertion,design}_*.cpp and tolerance_insertion.cpp
#                     (a study's samples through the insertion) — Ipopt, NLopt
# Headers of both live in lib/include/dualpeg/ (envelope.hpp belongs to solvers).
file(GLOB DUALPEG_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(DUALPEG_MODEL_SOURCES)
set(DUALPEG_SOLVER_SOURCES)
foreach(source ${DUALPEG_LIB_SOURCES})
  get_filename_component(name ${source} NAME)
  if(name MATCHES "^(envelope|insertion|design)_" OR name STREQUAL "tolerance_insertion.cpp")
    list(APPEND DUALPEG_SOLVER_SOURCES ${source})
  else()
    list(APPEND DUALPEG_MODEL_SOURCES ${source})
  endif()
endforeach()

set(DUALPEG_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(dualpeg_model ${DUALPEG_MODEL_SOURCES})
add_library(dualpeg::model ALIAS dualpeg_model)
target_include_directories(dualpeg_model PUBLIC
  $<BUILD_INTERFACE:${DUALPEG_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dualpeg_model PUBLIC cxx_std_20)
target_link_libraries(dualpeg_model PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)

add_library(dualpeg_solvers ${DUALPEG_SOLVER_SOURCES})
add_library(dualpeg::solvers ALIAS dualpeg_solvers)
target_link_libraries(dualpeg_solvers PUBLIC dualpeg_model
  PRIVATE fmt::fmt PkgConfig::IPOPT ${NLOPT_LIBRARIES})

# PIC so that the static libraries also link into the Python module.
set_target_properties(dualpeg_model PROPERTIES EXPORT_NAME model POSITION_INDEPENDENT_CODE ON)
set_target_properties(dualpeg_solvers PROPERTIES EXPORT_NAME solvers POSITION_INDEPENDENT_CODE ON)

# In-tree convenience: `dualpeg` = model + solvers (what the single library
# used to be). Not exported; downstream projects name the layers.
add_library(dualpeg INTERFACE)
target_link_libraries(dualpeg INTERFACE dualpeg_model dualpeg_solvers)

install(TARGETS dualpeg_model dualpeg_solvers EXPORT dualpegTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${DUALPEG_INCLUDE_DIR}/dualpeg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
