# core/control: the real-time control law (header-only). The no-allocation test is its own
# executable because it compiles Eigen with EIGEN_RUNTIME_NO_MALLOC and a counting operator new.
rwp_add_gtest(test_control
    SOURCES test_hildreth.cpp test_safety_filter.cpp test_kalman.cpp
        test_ecbf.cpp
    LIBS rwp_core_control
    LABELS control)
rwp_add_gtest(test_control_no_malloc
    SOURCES test_no_malloc.cpp
    LIBS rwp_core_control rwp_core_runtime
    LABELS control)
