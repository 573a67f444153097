# device/ tests. Every executable has its own main (test_main.cpp) with a QCoreApplication.
# Labels: (none) normal runs; slow = the 30 s stream; qemu = needs rwp-fw-qemu;
# bench = benchmarks, excluded from normal runs (ctest -LE bench).
set(CMAKE_AUTOMOC ON)

set(RWP_DEVICE_TEST_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)

rwp_add_gtest(rwp_device_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_csv_recorder.cpp test_simulated_link.cpp test_replay.cpp
    LIBS rwp_links)

rwp_add_gtest(rwp_device_serial_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_serial_sil.cpp test_trajectory.cpp test_param_store_sil.cpp
    LIBS rwp_links)

# the Link conformance suite: simulated board and rwp-fw-sil here, rwp-fw-qemu in the qemu group
rwp_add_gtest(rwp_device_conformance_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_conformance.cpp test_bit_identical.cpp
    LIBS rwp_links)

rwp_add_gtest(rwp_device_conformance_qemu_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_conformance_qemu.cpp
    LIBS rwp_links LABELS qemu TIMEOUT 300)

rwp_add_gtest(rwp_device_serial_slow_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_serial_sil_slow.cpp
    LIBS rwp_links LABELS slow TIMEOUT 120)

rwp_add_gtest(rwp_device_qemu_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_serial_qemu.cpp
    LIBS rwp_links LABELS qemu TIMEOUT 180)

# the recording process that the kill -9 test kills
add_executable(rwp_device_record_tool record_tool.cpp)
target_link_libraries(rwp_device_record_tool PRIVATE rwp_links)
rwp_set_warnings(rwp_device_record_tool)

rwp_add_gtest(rwp_device_kill9_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_kill9.cpp
    LIBS rwp_links TIMEOUT 240)
add_dependencies(rwp_device_kill9_tests rwp_device_record_tool)

rwp_add_gtest(rwp_device_bench
    SOURCES ${RWP_DEVICE_TEST_MAIN} bench_device.cpp
    LIBS rwp_links LABELS bench TIMEOUT 300)

# experiments as files and the runner on the simulated board (tests/app/test_rwpctl.py runs the
# same runner against rwp-fw-sil through rwpctl)
rwp_add_gtest(rwp_device_experiment_tests
    SOURCES ${RWP_DEVICE_TEST_MAIN} test_experiment.cpp
    LIBS rwp_lab TIMEOUT 120)

# a second client that ignores the one-client-per-port lock (issue 24: changes under a recording)
add_executable(rwp_param_poke param_poke.cpp)
target_link_libraries(rwp_param_poke PRIVATE rwp_core_protocol)
rwp_set_warnings(rwp_param_poke)

# the lab report (device/report): its tool for the file-size-limit test, and its own tests
add_executable(rwp_report_tool report_tool.cpp)
target_link_libraries(rwp_report_tool PRIVATE rwp_report)
rwp_set_warnings(rwp_report_tool)

add_test(NAME device_file_size_limit
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_file_size_limit.sh
        $<TARGET_FILE:rwp_device_record_tool> $<TARGET_FILE:rwp_report_tool>)
set_tests_properties(device_file_size_limit PROPERTIES TIMEOUT 120 LABELS device)

add_executable(rwp_report_tests test_report.cpp)
target_link_libraries(rwp_report_tests PRIVATE rwp_report GTest::gtest)
target_compile_definitions(rwp_report_tests PRIVATE RWP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rwp_set_warnings(rwp_report_tests)
gtest_discover_tests(rwp_report_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 120 LABELS device ENVIRONMENT QT_QPA_PLATFORM=offscreen)

# a recording over a link that damages ~1 % of the bytes states what it lost (issue 12)
if(TARGET rwp-fw-sil)
    add_test(NAME device_corrupting_relay
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_corrupting_relay.py
            $<TARGET_FILE:rwp-fw-sil> $<TARGET_FILE:rwp_device_record_tool>)
    set_tests_properties(device_corrupting_relay PROPERTIES TIMEOUT 90 LABELS device)
endif()
