# core/platform on every host (Linux, and Windows under wine): the program's location, the data
# folder lookup, durable file writes.
rwp_add_gtest(test_platform
    SOURCES test_platform.cpp
    LIBS rwp_core_platform
    LABELS platform)
