# The documentation (docs/conf.py): the site, built by the target `docs` into
# build/docs/html, and the man pages (docs/man/, from each subcommand's --help),
# built with everything else into build/docs/man and installed into
# share/man/man1. Sphinx reads the guide (MyST), Doxygen's XML of the public
# headers (Breathe) and the Python module's docstrings. Warnings are errors
# (-W; Doxygen: WARN_AS_ERROR), so a broken link or reference fails the build.
set(doxygen_out ${CMAKE_CURRENT_BINARY_DIR}/doxygen)
configure_file(Doxyfile.in ${doxygen_out}/Doxyfile @ONLY)

file(GLOB_RECURSE doc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.md
     ${CMAKE_CURRENT_SOURCE_DIR}/conf.py ${CMAKE_CURRENT_SOURCE_DIR}/_ext/*.py)
file(GLOB doc_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/include/dualpeg/*.hpp)

set(sphinx_env ${CMAKE_COMMAND} -E env
    DUALPEG_CLI=$<TARGET_FILE:dualpeg_cli>
    DUALPEG_DOXYGEN_XML=${doxygen_out}/xml
    DUALPEG_VERSION=${PROJECT_VERSION}
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    ${Python3_EXECUTABLE} -m sphinx -E -W --keep-going -q)

# The C++ API as XML, for Breathe (both builds read it).
add_custom_command(OUTPUT ${doxygen_out}/xml/index.xml
  COMMAND ${DOXYGEN_EXECUTABLE} ${doxygen_out}/Doxyfile
  DEPENDS ${doxygen_out}/Doxyfile ${doc_headers} ${CMAKE_CURRENT_SOURCE_DIR}/_ext/doxygen_filter.py
  WORKING_DIRECTORY ${doxygen_out}
  COMMENT "Doxygen: the C++ API of lib/include/dualpeg"
  VERBATIM)

# The one table of subcommands (docs/man/commands.tsv: name, TAB, summary).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/man/commands.tsv)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/man/commands.tsv command_rows REGEX "^[a-z]")
set(man_pages dualpeg)
foreach(row IN LISTS command_rows)
  string(REGEX REPLACE "\t.*" "" cmd "${row}")
  list(APPEND man_pages dualpeg-${cmd})
endforeach()
list(TRANSFORM man_pages APPEND .1 OUTPUT_VARIABLE man_files)
list(TRANSFORM man_files PREPEND ${CMAKE_CURRENT_BINARY_DIR}/man/ OUTPUT_VARIABLE man_outputs)
add_custom_command(OUTPUT ${man_outputs}
  COMMAND ${sphinx_env} -b man -d ${CMAKE_CURRENT_BINARY_DIR}/doctrees-man
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/man
  DEPENDS ${doc_sources} ${doxygen_out}/xml/index.xml dualpeg_cli dualpeg_python
  COMMENT "Sphinx: the man pages (build/docs/man)"
  VERBATIM)
add_custom_target(man ALL DEPENDS ${man_outputs})
install(FILES ${man_outputs} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

add_custom_target(docs
  COMMAND ${sphinx_env} -b html -d ${CMAKE_CURRENT_BINARY_DIR}/doctrees
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/html
  DEPENDS ${doxygen_out}/xml/index.xml
  COMMENT "Sphinx: the site (build/docs/html/index.html)"
  VERBATIM)
add_dependencies(docs dualpeg_cli dualpeg_python)
