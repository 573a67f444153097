# Google Benchmark executables (not tests): the control step, one Hildreth solve, the full 10 s
# paper-fig6 run and 1000 Monte Carlo runs. Run them from a Release build:
#   <build>/bin/bench_control  and  <build>/bin/bench_sim
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE rwp_core_control benchmark::benchmark
    benchmark::benchmark_main)
rwp_set_warnings(bench_control)

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE rwp_core_sim benchmark::benchmark
    benchmark::benchmark_main Threads::Threads)
target_compile_definitions(bench_sim PRIVATE RWP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rwp_set_warnings(bench_sim)

# GUI benchmark (drives the real main window; needs Qt and an X server, e.g. xvfb-run).
if(RWP_BUILD_QT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt)
    add_subdirectory(ui)
endif()
