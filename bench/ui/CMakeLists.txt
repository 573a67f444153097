# rwp_bench_gui: drives the real rwpbench main window with 1 kHz telemetry and reports replot
# time per frame, frames per second, the longest GUI-thread stall, CPU use and peak RSS.
# Run under an X server: xvfb-run -a -s "-screen 0 1600x1000x24" build/bin/rwp_bench_gui
set(CMAKE_AUTOMOC ON)
add_executable(rwp_bench_gui bench_gui.cpp)
target_link_libraries(rwp_bench_gui PRIVATE rwp_ui)
rwp_set_warnings(rwp_bench_gui)
if(TARGET rwp-fw-sil)
    add_dependencies(rwp_bench_gui rwp-fw-sil)
    target_compile_definitions(rwp_bench_gui PRIVATE RWP_FW_SIL="$<TARGET_FILE:rwp-fw-sil>")
endif()

# CI (issue 25): the replot cost must not grow with the history. One short run alternates the
# 10 s window and the full 10-minute history four times and fails (exit 3) when the ratio of
# their replot medians exceeds 1.5 (a ratio measured in one run holds on a busy machine; an
# absolute time does not). Label gui: ./rwp test runs it with the other timing-sensitive suites,
# one at a time.
find_program(RWP_XVFB_RUN xvfb-run)
if(RWP_BUILD_TESTS AND RWP_XVFB_RUN)
    add_test(NAME ui_bench_replot_ratio
        COMMAND ${RWP_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:rwp_bench_gui> -platform xcb
                --ratio-only --seconds 8 --rounds 4 --check-ratio 1.5)
    set_tests_properties(ui_bench_replot_ratio PROPERTIES LABELS gui TIMEOUT 180 ENVIRONMENT "RWP_NO_DIALOGS=1")
endif()
