# The Debian package (docs/install.md): `./rwp package` -> dist/rwp-bench_<version>_<arch>.deb.
# CPack's DEB generator over the install rules of every layer; the library dependencies are
# computed by dpkg-shlibdeps (CPACK_DEBIAN_PACKAGE_SHLIBDEPS), never listed by hand. What is not
# a shared library (QEMU for rwp-fw-qemu, the Teensy loader for flashing) is a recommendation.
#
# Installed layout:
#   /usr/bin                          rwpbench rwpsim rwpctl rwp-fw-sil rwp-fw-qemu
#   /usr/lib/rwp-bench                rwp-fw-qemu.elf (the emulated board's image)
#   /usr/share/rwp-bench              scenarios/ labs/ help/ translations/ firmware/ (cmake/RwpData.cmake)
#   /usr/share/applications, icons    the desktop entry and its icon
#   /usr/share/doc/rwp-bench          README, docs/*.md, copyright, changelog
#   /usr/share/man/man1               one page per tool
#   /usr/lib/udev/rules.d             60-rwp-bench-teensy.rules
include_guard(GLOBAL)
include(GNUInstallDirs)
include(RwpData)

set(RWP_PKG_DIR ${PROJECT_SOURCE_DIR}/resources/packaging)
set(RWP_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/${RWP_DATA_NAME})

# The Teensy 3.2 image (RWP_TEENSY_HEX, cmake/RwpData.cmake). ./rwp package builds it first; the
# installed-tree test fails a package made without it.
install(FILES ${RWP_TEENSY_HEX} DESTINATION ${RWP_INSTALL_DATA_DIR}/firmware OPTIONAL)

# Documentation: gzip -9n (no timestamp) where Debian policy wants it compressed.
find_program(RWP_GZIP gzip REQUIRED)
set(RWP_PKG_GEN ${CMAKE_BINARY_DIR}/packaging)
configure_file(${RWP_PKG_DIR}/changelog.in ${RWP_PKG_GEN}/changelog @ONLY)
file(GLOB RWP_MAN_PAGES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/man/*.1)
set(RWP_PKG_GZ ${RWP_PKG_GEN}/changelog.gz)
add_custom_command(OUTPUT ${RWP_PKG_GEN}/changelog.gz
    COMMAND ${RWP_GZIP} -9nc ${RWP_PKG_GEN}/changelog > ${RWP_PKG_GEN}/changelog.gz
    DEPENDS ${RWP_PKG_GEN}/changelog VERBATIM)
set(RWP_MAN_GZ)
foreach(m IN LISTS RWP_MAN_PAGES)
    get_filename_component(n ${m} NAME)
    add_custom_command(OUTPUT ${RWP_PKG_GEN}/${n}.gz
        COMMAND ${RWP_GZIP} -9nc ${m} > ${RWP_PKG_GEN}/${n}.gz
        DEPENDS ${m} VERBATIM)
    list(APPEND RWP_MAN_GZ ${RWP_PKG_GEN}/${n}.gz)
endforeach()
add_custom_target(rwp_package_docs ALL DEPENDS ${RWP_PKG_GEN}/changelog.gz ${RWP_MAN_GZ})
install(FILES ${RWP_PKG_GEN}/changelog.gz ${RWP_PKG_DIR}/copyright DESTINATION ${RWP_DOC_DIR})
install(FILES ${RWP_MAN_GZ} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${RWP_DOC_DIR})
file(GLOB RWP_DOC_PAGES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${RWP_DOC_PAGES} DESTINATION ${RWP_DOC_DIR}/docs)

# Desktop integration and the serial port.
install(FILES ${PROJECT_SOURCE_DIR}/resources/rwpbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/rwpbench.png
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/256x256/apps)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/rwpbench-64.png
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/64x64/apps RENAME rwpbench.png)
install(FILES ${RWP_PKG_DIR}/60-rwp-bench-teensy.rules DESTINATION lib/udev/rules.d)
install(FILES ${RWP_PKG_DIR}/rwp-bench.lintian-overrides
    DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME ${RWP_DATA_NAME})

# --- CPack ---------------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ${RWP_DATA_NAME})
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "RWP Bench developers")
set(CPACK_PACKAGE_CONTACT "RWP Bench developers <rwp-bench@users.noreply.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "lab bench for a reaction wheel pendulum with a safety barrier")
# The synopsis is CPACK_PACKAGE_DESCRIPTION_SUMMARY; this is the extended description (CPack
# indents it; an empty line becomes the " ." paragraph break).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "RWP Bench connects to a reaction wheel pendulum on a Teensy 3.2, kept
upright by an LQR and kept inside a safe set by a control barrier function
solved as a quadratic program on the board. The window streams the pendulum
angle, the barrier value and the motor voltage live, switches between the
continuous and the discrete barrier, tunes its parameters, runs lab
experiments and exports CSV recordings.

Without hardware it runs the same firmware against a simulated pendulum
(offline demo, a software-in-the-loop board on a pseudo-terminal, or an
emulated Cortex-M4 in QEMU). rwpsim reproduces the figures of the paper the
controller comes from; rwpctl scripts the board from a terminal.")
set(CPACK_PACKAGE_FILE_NAME "${RWP_DATA_NAME}_${PROJECT_VERSION}") # replaced by DEB-DEFAULT below
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qemu-system-arm, teensy-loader-cli")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-pandas")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${RWP_PKG_DIR}/postinst;${RWP_PKG_DIR}/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_SOURCE_DIR}/dist)
include(CPack)
