# Man pages and bash completion of the tools, built and installed.
#
# - Man pages: help2man turns each tool's --help and --version into TOOL.1 at build time, with the
#   hand-written sections of share/man/TOOL.h2m (NAME, EXIT STATUS, ENVIRONMENT, FILES,
#   EXAMPLES, SEE ALSO); share/man/qpath-help2man.sh runs it (and says how the help is read).
#   They are rebuilt whenever the tool is. Without help2man (share/setup/install-deps.sh
#   installs it) there are no man pages, and the build goes on.
# - Completion: share/completion/qpath.bash, one script for the three tools that reads the flags
#   from the tool's --help when completing; installed once under each tool's name, since
#   bash-completion loads completions/NAME for the command NAME.
include(GNUInstallDirs)

set(QPATH_TOOLS pathc pathcheck pathsim)
# The built pages (tests/docs.cmake reads them).
set(QPATH_MAN_DIR ${PROJECT_BINARY_DIR}/share/man/man1 CACHE INTERNAL "")
set(QPATH_COMPLETION ${PROJECT_SOURCE_DIR}/share/completion/qpath.bash)

find_program(QPATH_HELP2MAN help2man)
if(QPATH_HELP2MAN)
  set(QPATH_MAN_PAGES "")
  foreach(tool IN LISTS QPATH_TOOLS)
    if(NOT TARGET ${tool})
      continue()
    endif()
    set(page ${QPATH_MAN_DIR}/${tool}.1)
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${QPATH_MAN_DIR}
      COMMAND sh ${PROJECT_SOURCE_DIR}/share/man/qpath-help2man.sh $<TARGET_FILE:${tool}>
              ${PROJECT_SOURCE_DIR}/share/man/${tool}.h2m ${page}
      DEPENDS ${tool} ${PROJECT_SOURCE_DIR}/share/man/${tool}.h2m
              ${PROJECT_SOURCE_DIR}/share/man/qpath-help2man.sh
      COMMENT "Generating man page ${tool}.1 with help2man"
      VERBATIM)
    list(APPEND QPATH_MAN_PAGES ${page})
  endforeach()
  add_custom_target(qpath_man ALL DEPENDS ${QPATH_MAN_PAGES})
  install(FILES ${QPATH_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT docs)
else()
  message(STATUS "help2man not found: no man pages (share/setup/install-deps.sh installs it)")
endif()

foreach(tool IN LISTS QPATH_TOOLS)
  install(FILES ${QPATH_COMPLETION} RENAME ${tool}
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT docs)
endforeach()
