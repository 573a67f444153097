# The simulator and the board run one control step: the same scenario run by rwp::sim::simulate()
# and by the firmware application on the virtual rig (in-process, no serial port) gives the same
# closed loop.
rwp_add_gtest(test_sim_vs_board
    SOURCES test_sim_vs_board.cpp
    LIBS rwp_fw_app rwp_core_sim
    LABELS sim firmware)
