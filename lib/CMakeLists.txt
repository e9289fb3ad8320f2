# The libraries by layer (docs/design.md "Layers"), each with its own explicit list:
# a new source is added to the list of the layer it belongs to.
#   dualpeg::model    geometry, contacts, statics, diagram, sensor, states, wedging,
#                     tolerance laws and tallies, the envelope's model — Eigen only
#   dualpeg::solvers  the envelope, insertion and design solvers and a study's samples
#                     through the insertion (tolerance_insertion) — Ipopt, NLopt
# Headers of both live in lib/include/dualpeg/ (envelope.hpp belongs to solvers,
# envelope_model.hpp to the model); no model source includes a solvers header.
set(DUALPEG_MODEL_SOURCES
  src/cancel.cpp src/chamfer.cpp src/classifier.cpp src/contacts.cpp src/diagram.cpp
  src/envelope_model.cpp src/equilibrium.cpp src/geometry.cpp src/modes.cpp src/paper.cpp
  src/parse.cpp src/parts.cpp
  src/row.cpp src/row_chamfer.cpp src/row_diagram.cpp src/sensor.cpp src/state_wedging.cpp src/states.cpp src/wedging.cpp
  # tolerance studies, by role
  src/tolerance_laws.cpp src/tolerance_random.cpp src/tolerance_validate.cpp
  src/tolerance_evaluate.cpp src/tolerance_tally.cpp src/tolerance_run.cpp
  src/tolerance_summary.cpp src/tolerance_rows.cpp)
set(DUALPEG_SOLVER_SOURCES
  src/design_solver.cpp src/envelope_region.cpp src/envelope_solvers.cpp src/envelope_study.cpp
  src/insertion_active_set.cpp src/insertion_driver.cpp src/insertion_equilibrium.cpp
  src/insertion_ipopt.cpp src/insertion_model.cpp src/insertion_step.cpp src/ipopt_lock.cpp
  src/tolerance_insertion.cpp)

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
