# Black-box tests of the command-line tools (run the built executables; nothing links the app).
find_program(RWP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RWP_PYTHON3)
    find_program(RWP_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME rwpsim_design_cli
    COMMAND ${RWP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpsim_design.py $<TARGET_FILE:rwpsim>)
set_tests_properties(rwpsim_design_cli PROPERTIES TIMEOUT 60 LABELS app)
add_test(NAME rwpsim_metrics_cli
    COMMAND ${RWP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpsim_metrics.py $<TARGET_FILE:rwpsim>)
set_tests_properties(rwpsim_metrics_cli PROPERTIES TIMEOUT 120 LABELS app)
add_test(NAME rwpsim_recording_cli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpsim_recording.py $<TARGET_FILE:rwpsim>)
set_tests_properties(rwpsim_recording_cli PROPERTIES TIMEOUT 120 LABELS app)
if(TARGET rwpctl AND TARGET rwp-fw-sil)
    # rwpctl against the simulated board and rwp-fw-sil over its PTY (about 40 s)
    add_test(NAME rwpctl_cli
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpctl.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil> ${PROJECT_SOURCE_DIR})
    set_tests_properties(rwpctl_cli PROPERTIES TIMEOUT 240 LABELS app)
endif()
