# rwpctl: the board from a shell, Python or MATLAB (docs/rwpctl.md). Qt Core, plus Qt Gui through
# rwp_lab (its experiment report) for the report's PDF (offscreen platform); never Widgets.
set(CMAKE_AUTOMOC ON)
add_executable(rwpctl main.cpp ctl.cpp ctl.hpp support.cpp support.hpp cmd_board.cpp cmd_run.cpp flash.cpp flash.hpp)
target_link_libraries(rwpctl PRIVATE rwp_links rwp_lab)
target_compile_definitions(rwpctl PRIVATE RWP_APP_VERSION_CTL="${PROJECT_VERSION}")
rwp_set_warnings(rwpctl)
add_dependencies(rwpctl rwp_data) # the shipped labs and their scenarios
install(TARGETS rwpctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
