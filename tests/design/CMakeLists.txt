rwp_add_gtest(test_design SOURCES test_design.cpp test_pendulum_design.cpp test_estimator_design.cpp
    LIBS rwp_core_design)
target_include_directories(test_design PRIVATE ${PROJECT_SOURCE_DIR}/tests)
