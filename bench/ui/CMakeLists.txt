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
