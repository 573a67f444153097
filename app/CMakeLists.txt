# rwpsim: command-line design/simulation tool. Each sub-command lives in its own cmd_*.cpp.
file(GLOB RWPSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rwpsim/*.cpp)
add_executable(rwpsim ${RWPSIM_SOURCES})
target_link_libraries(rwpsim PRIVATE rwp::core rwp::recording)
if(RWP_BUILD_QT)
    # Only for --plot (QCustomPlot offscreen); the simulation itself never touches Qt.
    target_link_libraries(rwpsim PRIVATE Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6)
    target_compile_definitions(rwpsim PRIVATE RWP_HAVE_QT=1)
endif()
rwp_set_warnings(rwpsim)
add_dependencies(rwpsim rwp_data) # its scenarios, staged in <build>/share/rwp-bench
install(TARGETS rwpsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rwpbench/CMakeLists.txt AND RWP_BUILD_QT)
    add_subdirectory(rwpbench)
endif()

if(RWP_BUILD_QT)
    add_subdirectory(rwpctl)
endif()
