# core/metrics: per-pulse and whole-run metrics on synthetic series with known answers.
rwp_add_gtest(test_metrics
    SOURCES test_metrics.cpp
    LIBS rwp_core_metrics
    LABELS metrics)
