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
    # The tests against rwp-fw-sil share the RESOURCE_LOCK rwp_sil_pty: one at a time. PTY
    # numbers are reused as soon as a SIL exits, and the serial lock files (LCK..pts_N) are
    # named by the number, so a client of one test that is still ending could otherwise be
    # taken for a second client of the next test's board (seen once under ASan at -j2).
    # rwpctl against the simulated board and rwp-fw-sil over its PTY (about 40 s)
    add_test(NAME rwpctl_cli
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpctl.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil> ${PROJECT_SOURCE_DIR})
    set_tests_properties(rwpctl_cli PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 240 LABELS app)
    # rwpctl flash with a stand-in loader on PATH and rwp-fw-sil as the board that comes back;
    # the real Teensy image when the teensy31 preset built it (./rwp test does, first)
    add_test(NAME rwpctl_flash
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpctl_flash.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil> ${RWP_TEENSY_HEX})
    set_tests_properties(rwpctl_flash PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 180 LABELS app)
    # serial-port failures in plain words (a second user through setpriv when run as root)
    add_test(NAME rwpctl_port_errors
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_port_errors.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil>)
    set_tests_properties(rwpctl_port_errors PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 120 LABELS app)
    # issue 24: limits, memory, SIGTERM, summaries = the files, two clients, refusal reasons
    # (about 40 s)
    add_test(NAME rwpctl_truth
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpctl_truth.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil> $<TARGET_FILE:rwp_param_poke>)
    set_tests_properties(rwpctl_truth PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 480 LABELS app)
    # issue 23: labs 1-3 from the demo and from a board left armed and fallen (about 60 s)
    add_test(NAME rwpctl_labs_any_state
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpctl_labs.py $<TARGET_FILE:rwpctl>
                $<TARGET_FILE:rwp-fw-sil> ${PROJECT_SOURCE_DIR})
    set_tests_properties(rwpctl_labs_any_state PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 400 LABELS app)
endif()
if(TARGET rwpbench AND TARGET rwp-fw-sil)
    # issue 24: rwpbench --port --record --quit-after with the board killed mid-run (about 10 s;
    # the offscreen platform, no display needed)
    add_test(NAME rwpbench_board_killed
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rwpbench_board_killed.py
                $<TARGET_FILE:rwpbench> $<TARGET_FILE:rwp-fw-sil>)
    set_tests_properties(rwpbench_board_killed PROPERTIES RESOURCE_LOCK rwp_sil_pty TIMEOUT 120 LABELS "app;gui")
endif()
