# What a Debian package of imutrace holds beside the two executables (app/), and how CPack
# builds it (packaging/dev.sh deb): the desktop entry, its icon, AppStream metainfo, manual pages
# made by help2man from each program's --help, the simulated sample trial, the copyright and
# changelog files Debian asks for.
set(IMUTRACE_APP_ID org.imutrace.imutrace)
set(linux ${CMAKE_CURRENT_LIST_DIR}/linux)
install(FILES ${linux}/${IMUTRACE_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${linux}/${IMUTRACE_APP_ID}.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${linux}/${IMUTRACE_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/samples/simulated-pipe
        DESTINATION ${CMAKE_INSTALL_DATADIR}/imutrace/samples PATTERN "*.autosave" EXCLUDE PATTERN "*~" EXCLUDE)
install(FILES ${linux}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Debian wants its manual pages and changelog compressed, without a time stamp (gzip -n).
function(imutrace_gzip_install source destination)
  get_filename_component(name ${source} NAME)
  set(copy ${CMAKE_CURRENT_BINARY_DIR}/packaging/gzip/${name})
  set(zipped ${copy}.gz)
  add_custom_command(OUTPUT ${zipped} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${copy}
                     COMMAND gzip -9nf ${copy} DEPENDS ${source} VERBATIM)
  add_custom_target(gzip_${name} ALL DEPENDS ${zipped})
  install(FILES ${zipped} DESTINATION ${destination})
endfunction()
imutrace_gzip_install(${linux}/changelog ${CMAKE_INSTALL_DOCDIR})

find_program(HELP2MAN help2man)
if(IMUTRACE_SANITIZE OR IMUTRACE_FUZZ)
  # Not packaged: no manual pages (a sanitized program's --help is not what a page should run).
elseif(HELP2MAN)
  foreach(program imutrace-cli imutrace)
    if(NOT TARGET ${program})
      continue()
    endif()
    set(page ${CMAKE_CURRENT_BINARY_DIR}/packaging/${program}.1)
    # (The workbench answers --help and --version without a display.)
    add_custom_command(OUTPUT ${page}
                       COMMAND ${HELP2MAN} --no-info --section=1 --include=${linux}/${program}.h2m --output=${page}
                               $<TARGET_FILE:${program}>
                       DEPENDS ${program} ${linux}/${program}.h2m VERBATIM)
    imutrace_gzip_install(${page} ${CMAKE_INSTALL_MANDIR}/man1)
  endforeach()
else()
  message(STATUS "help2man not found: no manual pages (packaging/install-deps.sh installs it)")
endif()

set(CPACK_PACKAGE_NAME imutrace)
set(CPACK_PACKAGE_VENDOR "imutrace developers")
set(CPACK_PACKAGE_CONTACT "imutrace developers <imutrace-dev@lists.imutrace.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "IMU trajectory workbench for pneumatic-conveying studies")
# (Lines of at most 80 characters, as Debian's control files want them.)
set(CPACK_PACKAGE_DESCRIPTION
    "imutrace turns the logs of a small IMU (MetaWear/MetaBase exports, generic CSV
files) into a trustworthy 3D trajectory: timing health, calibration, Allan
deviation, phases, an error-state Kalman filter and smoother with a standard
deviation on every estimate, charts, a 3D view of the trajectory in its pipe
and exports for publications. imutrace-cli does the same without a display.")
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Files and folders as Debian installs them, whatever the umask of the build.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                                WORLD_READ WORLD_EXECUTE)
include(CPack)
