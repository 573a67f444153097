# core/sim: virtual plant, scenarios, closed-loop simulator (the JSON reader: tests/json).
rwp_add_gtest(test_sim
    SOURCES test_plant.cpp test_scenario.cpp test_simulator.cpp test_estimation.cpp
        test_ecbf_closed_loop.cpp test_scenario_params.cpp
    LIBS rwp_core_sim
    LABELS sim)
