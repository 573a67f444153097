# Teensy 3.2 target, host side (label "teensy"):
#  - test_teensy_hal: firmware/teensy/src/hal_teensy.cpp against a recording fake of the
#    Teensyduino calls it makes (fake_arduino/, written for these tests, not the core);
#  - teensy31_platformio_flags: platformio.ini's build_flags == the flags the CMake image uses
#    (firmware/teensy/cmake/teensy31_flags.cmake, exported here at configure time), plus two
#    mutated copies that must fail;
#  - teensy31_check_image: the budget / no-heap checker of the image fails on offending objects.
# The image itself is built by the teensy31 preset (./rwp test does it first).

rwp_add_gtest(test_teensy_hal
    SOURCES test_teensy_hal.cpp fake_arduino/fake_arduino.cpp
        ${PROJECT_SOURCE_DIR}/firmware/teensy/src/hal_teensy.cpp
    LIBS
    LABELS teensy)
target_include_directories(test_teensy_hal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fake_arduino
    ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})

find_program(RWP_PYTHON3_TEENSY NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RWP_PYTHON3_TEENSY)
    find_program(RWP_PYTHON3_TEENSY NAMES python3 REQUIRED)
endif()

include(${PROJECT_SOURCE_DIR}/firmware/teensy/cmake/teensy31_flags.cmake)
get_target_property(RWP_EIGEN_DIRS Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET RWP_EIGEN_DIRS 0 RWP_EIGEN_DIR)
set(RWP_FLAGS_FILE ${CMAKE_CURRENT_BINARY_DIR}/teensy31_flags.txt)
rwp_teensy31_write_flags(${RWP_FLAGS_FILE} ${PROJECT_SOURCE_DIR} ${RWP_EIGEN_DIR})
set(RWP_PIO_INI ${PROJECT_SOURCE_DIR}/firmware/teensy/platformio.ini)
set(RWP_COMPARE ${CMAKE_CURRENT_SOURCE_DIR}/compare_platformio_flags.py)
add_test(NAME teensy31_platformio_flags
    COMMAND ${RWP_PYTHON3_TEENSY} ${RWP_COMPARE} --ini ${RWP_PIO_INI} --flags ${RWP_FLAGS_FILE}
        --root ${PROJECT_SOURCE_DIR} --eigen ${RWP_EIGEN_DIR})
# The comparison must notice a change on either side.
add_test(NAME teensy31_platformio_flags_detects_changes
    COMMAND ${RWP_PYTHON3_TEENSY} ${RWP_COMPARE} --ini ${RWP_PIO_INI} --flags ${RWP_FLAGS_FILE}
        --root ${PROJECT_SOURCE_DIR} --eigen ${RWP_EIGEN_DIR} --self-test)
set_tests_properties(teensy31_platformio_flags teensy31_platformio_flags_detects_changes
    PROPERTIES LABELS teensy TIMEOUT 60)

find_program(RWP_ARM_GXX_FOR_TESTS arm-none-eabi-g++)
find_program(RWP_ARM_NM_FOR_TESTS arm-none-eabi-nm)
find_program(RWP_ARM_OBJDUMP_FOR_TESTS arm-none-eabi-objdump)
find_program(RWP_ARM_OBJCOPY_FOR_TESTS arm-none-eabi-objcopy)
if(RWP_ARM_GXX_FOR_TESTS AND RWP_ARM_NM_FOR_TESTS AND RWP_ARM_OBJDUMP_FOR_TESTS
        AND RWP_ARM_OBJCOPY_FOR_TESTS)
    add_test(NAME teensy31_check_image
        COMMAND ${RWP_PYTHON3_TEENSY} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_image.py
            --checker ${PROJECT_SOURCE_DIR}/firmware/teensy/cmake/check_image.py
            --gxx ${RWP_ARM_GXX_FOR_TESTS} --nm ${RWP_ARM_NM_FOR_TESTS}
            --objdump ${RWP_ARM_OBJDUMP_FOR_TESTS} --objcopy ${RWP_ARM_OBJCOPY_FOR_TESTS}
            --workdir ${CMAKE_CURRENT_BINARY_DIR}/check_image)
    set_tests_properties(teensy31_check_image PROPERTIES LABELS teensy TIMEOUT 120)
endif()
