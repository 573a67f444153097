# Labels: rwp_add_gtest passes LABELS inside gtest_discover_tests(PROPERTIES ...), where a
# ';'-list would be split into property/value pairs, so each suite gets exactly one label:
# "firmware" (in-process + SIL over a PTY), "qemu" (everything that needs qemu-system-arm).
# Firmware tests: the application over a fake HAL (in-process), and integration tests over a
# real PTY against rwp-fw-sil and, if the QEMU image is built and qemu-system-arm exists,
# rwp-fw-qemu (label "qemu"); plus the firmware self-test image on the emulated Cortex-M4.

rwp_add_gtest(test_firmware_app
    SOURCES test_firmware_app.cpp test_firmware_mode_switch.cpp test_firmware_params_store.cpp
        test_firmware_balance.cpp test_firmware_parts.cpp
    LIBS rwp_fw_app
    LABELS firmware)

if(NOT WIN32) # a real PTY against rwp-fw-sil (POSIX)
    add_library(rwp_fw_test_client STATIC fw_client.cpp)
    target_link_libraries(rwp_fw_test_client PUBLIC rwp_core_protocol)
    target_include_directories(rwp_fw_test_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    rwp_set_warnings(rwp_fw_test_client)

    rwp_add_gtest(test_fw_sil_pty
        SOURCES test_fw_pty.cpp
        LIBS rwp_fw_test_client
        LABELS firmware
        TIMEOUT 120)
    target_compile_definitions(test_fw_sil_pty PRIVATE RWP_FW_UNDER_TEST="rwp-fw-sil")
    add_dependencies(test_fw_sil_pty rwp-fw-sil)
endif()

find_program(RWP_QEMU_SYSTEM_ARM_FOR_TESTS qemu-system-arm)
if(RWP_FW_QEMU_AVAILABLE AND RWP_QEMU_SYSTEM_ARM_FOR_TESTS)
    rwp_add_gtest(test_fw_qemu_pty
        SOURCES test_fw_pty.cpp
        LIBS rwp_fw_test_client
        LABELS qemu
        TIMEOUT 300)
    target_compile_definitions(test_fw_qemu_pty PRIVATE RWP_FW_UNDER_TEST="rwp-fw-qemu")
    add_dependencies(test_fw_qemu_pty rwp-fw-qemu)

    # The firmware's own tests on the emulated Cortex-M4: semihosting exit status -> ctest.
    add_test(NAME firmware_qemu_selftest
        COMMAND ${RWP_QEMU_SYSTEM_ARM_FOR_TESTS} -M mps2-an386 -nographic -monitor none
            -serial null -icount shift=0 -semihosting-config enable=on,target=native
            -kernel ${CMAKE_BINARY_DIR}/bin/rwp-fw-qemu-selftest.elf)
    set_tests_properties(firmware_qemu_selftest PROPERTIES LABELS qemu TIMEOUT 120)
endif()

if(RWP_FW_QEMU_AVAILABLE AND RWP_QEMU_SYSTEM_ARM_FOR_TESTS)
    # Instructions per control step in each mode (printed), on the emulated Cortex-M4 with
    # -icount shift=0, with the default Kalman filter and robust barrier; fails if the image
    # cannot arm or crashes, or if a tick (interrupt context) exceeds 7,200 instructions.
    add_test(NAME firmware_qemu_bench
        COMMAND ${RWP_QEMU_SYSTEM_ARM_FOR_TESTS} -M mps2-an386 -nographic -monitor none
            -serial null -icount shift=0 -semihosting-config enable=on,target=native
            -kernel ${CMAKE_BINARY_DIR}/bin/rwp-fw-qemu-bench.elf)
    set_tests_properties(firmware_qemu_bench PROPERTIES LABELS qemu TIMEOUT 120)
endif()
