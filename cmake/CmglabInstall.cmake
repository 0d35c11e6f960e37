# SPDX-License-Identifier: MIT
# Installation and the Debian package.
#
#   cmake --install build [--prefix /usr]      installs the layout below
#   (cd build && cpack -G DEB)                 builds cmglab_<version>_<arch>.deb
#
# Layout (prefix /usr):
#   bin/cmglab, bin/cmglab-rig (every app executable named cmglab*, e.g. cmglab-gui)
#   share/cmglab/resources/             rig files, presets (core/common/resource_paths.h finds
#                                       them from <exe>/../share/cmglab/resources)
#   share/applications/org.cmglab.cmglab.desktop, share/metainfo/org.cmglab.cmglab.metainfo.xml,
#   share/icons/hicolor/{scalable,16x16,...,256x256}/apps/cmglab.{svg,png}   (GUI builds)
#   share/man/man1/cmglab.1.gz, cmglab-rig.1.gz (help2man from --help, at build time)
#   share/doc/cmglab/copyright, README.md, third-party.md
#   /etc/security/limits.d/95-cmglab.conf   SCHED_FIFO for the group cmglab
include(GNUInstallDirs)

set(CMGLAB_APP_ID org.cmglab.cmglab)
set(CMGLAB_RELEASE_DATE 2026-12-21)  # of CMGLAB_VERSION, for the AppStream <release>
set(CMGLAB_PACKAGING_DIR ${PROJECT_SOURCE_DIR}/packaging)

# ---- executables: every target named cmglab* that app/ (recursively) or devices/ defines ----
# (devices/firmware/ is not searched: its cmglab-fw-schema is a build tool, not shipped.)
function(cmglab_collect_executables dir recurse out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(found "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "^cmglab")
      list(APPEND found ${t})
    endif()
  endforeach()
  set(subdirs "")
  if(recurse)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  endif()
  foreach(sub IN LISTS subdirs)
    cmglab_collect_executables(${sub} ON more)
    list(APPEND found ${more})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
set(CMGLAB_APP_EXECUTABLES "")
foreach(dir app devices)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST CMGLAB_SKIP)
    set(recurse OFF)
    if(dir STREQUAL "app")
      set(recurse ON)
    endif()
    cmglab_collect_executables(${PROJECT_SOURCE_DIR}/${dir} ${recurse} found)
    list(APPEND CMGLAB_APP_EXECUTABLES ${found})
  endif()
endforeach()
list(REMOVE_DUPLICATES CMGLAB_APP_EXECUTABLES)
install(TARGETS ${CMGLAB_APP_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- data ----
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmglab/resources)
install(FILES ${CMGLAB_PACKAGING_DIR}/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/third-party.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# pam_limits reads /etc/security/limits.d only. Into a package (DESTDIR) or a system prefix it
# goes there; a private prefix (~/opt) gets it under <prefix>/etc with a note to copy it as root.
install(CODE "
  set(limits_src \"${CMGLAB_PACKAGING_DIR}/95-cmglab.conf\")
  if(DEFINED ENV{DESTDIR} OR CMAKE_INSTALL_PREFIX MATCHES \"^/usr(/local)?/?$\")
    set(limits_dir \"/etc/security/limits.d\")
  else()
    set(limits_dir \"\${CMAKE_INSTALL_PREFIX}/etc/security/limits.d\")
    message(STATUS \"cmglab: copy \${limits_dir}/95-cmglab.conf to /etc/security/limits.d as root \"
                   \"for SCHED_FIFO in the group cmglab\")
  endif()
  # file(INSTALL) prepends DESTDIR itself.
  file(INSTALL DESTINATION \"\${limits_dir}\" TYPE FILE FILES \"\${limits_src}\")
")

# ---- man pages: help2man from the binaries' own --help and --version, at build time ----
find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
if(HELP2MAN_EXECUTABLE AND GZIP_EXECUTABLE)
  set(man_pages "")
  foreach(prog cmglab cmglab-rig)
    if(NOT TARGET ${prog})
      continue()
    endif()
    set(page ${CMAKE_BINARY_DIR}/man/${prog}.1)
    if(prog STREQUAL "cmglab")
      set(name "control-moment-gyroscope laboratory: rigs, sequences, live plots, headless runs")
    else()
      set(name "rig emulator speaking the cmglab wire protocol")
    endif()
    add_custom_command(
      OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      # No display: `cmglab --help` must never try to open the GUI.
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
              ${HELP2MAN_EXECUTABLE} --no-info --section=1 --name=${name}
              --include=${CMGLAB_PACKAGING_DIR}/${prog}.h2m --output=${page} $<TARGET_FILE:${prog}>
      COMMAND ${GZIP_EXECUTABLE} -9nf ${page}
      DEPENDS ${prog} ${CMGLAB_PACKAGING_DIR}/${prog}.h2m
      COMMENT "help2man ${prog}.1"
      VERBATIM)
    list(APPEND man_pages ${page}.gz)
  endforeach()
  add_custom_target(cmglab_man_pages ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man or gzip not found: no man pages (Debian: apt install help2man)")
endif()

# ---- desktop integration (GUI builds): .desktop, AppStream metainfo, icons ----
if(CMGLAB_BUILD_GUI AND TARGET Qt5::Svg)
  install(FILES ${CMGLAB_PACKAGING_DIR}/${CMGLAB_APP_ID}.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  set(CMGLAB_VERSION ${PROJECT_VERSION})
  configure_file(${CMGLAB_PACKAGING_DIR}/${CMGLAB_APP_ID}.metainfo.xml
                 ${CMAKE_BINARY_DIR}/packaging/${CMGLAB_APP_ID}.metainfo.xml @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/packaging/${CMGLAB_APP_ID}.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES ${CMGLAB_PACKAGING_DIR}/icons/cmglab.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  # The PNG sizes desktops without an SVG loader use, rendered by Qt's SVG renderer.
  add_executable(render_icon ${CMGLAB_PACKAGING_DIR}/render_icon.cpp)
  target_link_libraries(render_icon PRIVATE Qt5::Svg Qt5::Gui)
  set(pngs "")
  foreach(size 16 24 32 48 64 128 256)
    set(png ${CMAKE_BINARY_DIR}/icons/${size}x${size}/cmglab.png)
    add_custom_command(
      OUTPUT ${png}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/icons/${size}x${size}
      COMMAND render_icon ${CMGLAB_PACKAGING_DIR}/icons/cmglab.svg ${png} ${size}
      DEPENDS render_icon ${CMGLAB_PACKAGING_DIR}/icons/cmglab.svg
      COMMENT "icon ${size}x${size}"
      VERBATIM)
    list(APPEND pngs ${png})
    install(FILES ${png} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
  endforeach()
  add_custom_target(cmglab_icons ALL DEPENDS ${pngs})

  # Translations (scripts/update-translations.sh): translations/cmglab_<lang>.ts compiled into
  # <build>/translations, where the build-tree binary looks, and installed beside the resources.
  file(GLOB cmglab_ts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/translations/cmglab_*.ts)
  find_program(CMGLAB_LRELEASE lrelease HINTS /usr/lib/qt5/bin /usr/lib/x86_64-linux-gnu/qt5/bin)
  if(cmglab_ts AND CMGLAB_LRELEASE)
    set(qms "")
    foreach(ts IN LISTS cmglab_ts)
      get_filename_component(base ${ts} NAME_WE)
      set(qm ${CMAKE_BINARY_DIR}/translations/${base}.qm)
      add_custom_command(OUTPUT ${qm}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/translations
        COMMAND ${CMGLAB_LRELEASE} -silent ${ts} -qm ${qm}
        DEPENDS ${ts} VERBATIM)
      list(APPEND qms ${qm})
    endforeach()
    add_custom_target(cmglab_translations ALL DEPENDS ${qms})
    install(FILES ${qms} DESTINATION ${CMAKE_INSTALL_DATADIR}/cmglab/translations)
  endif()
endif()

# ---- the Debian package ----
set(CMGLAB_PACKAGE_MAINTAINER "cmglab developers <cmglab@example.org>" CACHE STRING
    "Maintainer field of the Debian package (\"Name <email>\")")
set(CPACK_PACKAGE_NAME cmglab)
set(CPACK_PACKAGE_VENDOR "cmglab")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${CMGLAB_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "control-moment-gyroscope laboratory: rigs, plots, tuning")
set(CPACK_PACKAGE_DESCRIPTION
    "cmglab drives control-moment-gyroscope laboratory rigs (ECP Model 750, a gyro-stabilised
two-wheeler, a four-CMG picosatellite bench) against their simulated twins or the real
hardware over serial or TCP: a Qt desktop program with live plots, live parameter tuning,
maneuver sequences with acceptance checks and a 3D momentum-envelope view, a headless runner
for CI (cmglab run) and a rig emulator (cmglab-rig).")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
# DESTDIR staging with the real prefix: install(CODE) above sees DESTDIR and puts the limits
# file under /etc, not under the prefix.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The Qt plugins are loaded at run time, so shlibdeps cannot see them: the platform plugin
# (xcb, in libqt5gui5) comes with Qt's libraries; the SVG icon engine the window icon and the
# icon theme need is libqt5svg5's, which the GUI also links. groupadd (passwd) makes the group.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
# The Python module (python/) imports numpy and is built for this python3's ABI.
if(TARGET cmglab_python)
  string(APPEND CPACK_DEBIAN_PACKAGE_RECOMMENDS
         ", python3 (>= ${CMGLAB_PYTHON_VERSION}), python3 (<< ${CMGLAB_PYTHON_NEXT}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMGLAB_PACKAGING_DIR}/debian/postinst ${CMGLAB_PACKAGING_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
