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
