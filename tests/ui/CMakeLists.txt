# GUI tests (QtTest) in a real X window: each run starts its own Xvfb through xvfb-run.
# Label "gui"; the plain decimation test is label "ui".
set(CMAKE_AUTOMOC ON)

rwp_add_gtest(test_ui_plot_history
    SOURCES test_plot_history.cpp
    LIBS rwp_ui_core
    LABELS ui)

rwp_add_gtest(test_ui_session
    SOURCES test_session.cpp
    LIBS rwp_ui_core
    LABELS ui)

# The translations: fails when a .ts is out of date with the sources (a tr() string added,
# changed or removed without tools/translations.py update) or holds an unfinished translation.
find_program(RWP_TS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RWP_TS_PYTHON3 AND TARGET Qt6::lupdate)
    add_test(NAME ui_translations
        COMMAND ${RWP_TS_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/translations.py check
                --lupdate $<TARGET_FILE:Qt6::lupdate>)
    set_tests_properties(ui_translations PROPERTIES LABELS ui TIMEOUT 60)
endif()

find_program(RWP_XVFB_RUN xvfb-run)

# A QtTest executable in its own Xvfb (label gui; dialogs answer themselves).
function(rwp_add_xvfb_qtest name target timeout)
    add_test(NAME ${name}
        COMMAND ${RWP_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${target}> -platform xcb)
    set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT ${timeout} ENVIRONMENT "RWP_NO_DIALOGS=1")
endfunction()

add_executable(test_ui_main_window test_main_window.cpp)
target_link_libraries(test_ui_main_window PRIVATE rwp_ui Qt6::Test)
target_compile_definitions(test_ui_main_window PRIVATE RWP_BINARY_DIR="${PROJECT_BINARY_DIR}")
rwp_set_warnings(test_ui_main_window)
if(TARGET rwp-fw-sil)
    add_dependencies(test_ui_main_window rwp-fw-sil)
    target_compile_definitions(test_ui_main_window PRIVATE RWP_FW_SIL="$<TARGET_FILE:rwp-fw-sil>")
endif()

if(RWP_XVFB_RUN)
    rwp_add_xvfb_qtest(ui_main_window test_ui_main_window 300)
    # Debian's python3 (python3-pandas), not a pyenv shim
    find_program(RWP_UI_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
    if(RWP_UI_PYTHON3 AND TARGET rwpbench)
        add_test(NAME ui_cli_record
            COMMAND ${RWP_UI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_record.py
                    ${RWP_XVFB_RUN} $<TARGET_FILE:rwpbench>)
        set_tests_properties(ui_cli_record PROPERTIES LABELS gui TIMEOUT 120)
        add_test(NAME ui_cli_startup
            COMMAND ${RWP_UI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_startup.py
                    ${RWP_XVFB_RUN} $<TARGET_FILE:rwpbench>)
        set_tests_properties(ui_cli_startup PROPERTIES LABELS gui TIMEOUT 120)
    endif()
else()
    message(STATUS "xvfb-run not found (Debian package xvfb): GUI tests not registered")
endif()

# Board > Update firmware... with the stand-in loader and rwp-fw-sil as the board that comes back.
if(TARGET rwp-fw-sil)
    add_executable(test_firmware_dialog test_firmware_dialog.cpp)
    target_link_libraries(test_firmware_dialog PRIVATE rwp_ui Qt6::Test)
    rwp_set_warnings(test_firmware_dialog)
    add_dependencies(test_firmware_dialog rwp-fw-sil)
    target_compile_definitions(test_firmware_dialog PRIVATE RWP_FW_SIL="$<TARGET_FILE:rwp-fw-sil>"
        RWP_TEENSY_HEX="${RWP_TEENSY_HEX}"
        RWP_STANDIN_LOADER="${PROJECT_SOURCE_DIR}/tests/common/stand_in_teensy_loader.py")
    if(RWP_XVFB_RUN)
        rwp_add_xvfb_qtest(ui_firmware_dialog test_firmware_dialog 120)
    endif()
endif()

# The GUI benchmark lives in bench/ui (added by bench/CMakeLists.txt; not a test).

# The lab workflow (issue 12): replay transport, A/B cursors, Compare, metrics, experiments.
add_executable(test_lab_gui test_lab_gui.cpp)
target_link_libraries(test_lab_gui PRIVATE rwp_ui Qt6::Test)
rwp_set_warnings(test_lab_gui)
target_compile_definitions(test_lab_gui PRIVATE RWP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET rwpsim)
    add_dependencies(test_lab_gui rwpsim)
    target_compile_definitions(test_lab_gui PRIVATE RWP_RWPSIM="$<TARGET_FILE:rwpsim>")
endif()
if(RWP_XVFB_RUN)
    rwp_add_xvfb_qtest(ui_lab_gui test_lab_gui 120)
endif()

# The live plots' frames (issue 25): drawing bounded whatever the history, the dense-line
# drawing inks where QCustomPlot does, bounded phase-portrait dots, nothing drawn at rest.
add_executable(test_ui_plot_frames test_plot_frames.cpp)
target_link_libraries(test_ui_plot_frames PRIVATE rwp_ui Qt6::Test)
rwp_set_warnings(test_ui_plot_frames)
if(RWP_XVFB_RUN)
    rwp_add_xvfb_qtest(ui_plot_frames test_ui_plot_frames 180)
endif()
