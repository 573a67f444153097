# The data folder: what the tools read at run time besides their own code (scenarios, labs, the
# guide, translations, firmware images). One list, used twice:
#   staged   <build>/share/rwp-bench/...  so the tools in <build>/bin find it exactly as they do
#            when installed (core/platform: <exe>/../share/rwp-bench), never via the source tree;
#   install  <prefix>/share/rwp-bench/... (the Debian package: /usr/share/rwp-bench).
include_guard(GLOBAL)
include(GNUInstallDirs)

set(RWP_DATA_NAME rwp-bench)
set(RWP_STAGED_DATA_DIR ${CMAKE_BINARY_DIR}/share/${RWP_DATA_NAME})
set(RWP_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/${RWP_DATA_NAME})
# The Teensy 3.2 image, built by the preset teensy31 against the real Teensyduino core (its own
# build tree): shipped in share/rwp-bench/firmware, the default image of rwpctl flash.
set(RWP_TEENSY_HEX "${PROJECT_SOURCE_DIR}/build-teensy31/bin/rwp-fw-teensy31.hex" CACHE FILEPATH
    "the Teensy 3.2 image to ship in share/rwp-bench/firmware")

if(NOT TARGET rwp_data)
    add_custom_target(rwp_data ALL)
endif()

# rwp_add_data(<subdir> FILES <files...> [DEPENDS <targets...>])
# Stages each file into <build>/share/rwp-bench/<subdir>/ (re-copied when it changes) and
# installs it into share/rwp-bench/<subdir>/. DEPENDS: targets that generate the files.
function(rwp_add_data subdir)
    cmake_parse_arguments(ARG "" "" "FILES;DEPENDS" ${ARGN})
    set(outs)
    foreach(f IN LISTS ARG_FILES)
        get_filename_component(n "${f}" NAME)
        set(o ${RWP_STAGED_DATA_DIR}/${subdir}/${n})
        add_custom_command(OUTPUT ${o}
            COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${o}
            DEPENDS ${f} ${ARG_DEPENDS} VERBATIM)
        list(APPEND outs ${o})
    endforeach()
    string(MAKE_C_IDENTIFIER "rwp_data_${subdir}" t)
    add_custom_target(${t} DEPENDS ${outs})
    if(ARG_DEPENDS)
        add_dependencies(${t} ${ARG_DEPENDS})
    endif()
    add_dependencies(rwp_data ${t})
    install(FILES ${ARG_FILES} DESTINATION ${RWP_INSTALL_DATA_DIR}/${subdir})
endfunction()
