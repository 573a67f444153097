# core/sim: virtual plant, JSON reader, scenarios, closed-loop simulator.
rwp_add_gtest(test_sim
    SOURCES test_plant.cpp test_json.cpp test_scenario.cpp test_simulator.cpp test_estimation.cpp
        test_ecbf_closed_loop.cpp test_scenario_params.cpp
    LIBS rwp_core_sim
    LABELS sim)
