# rwpbench: the lab-bench GUI (ui/ does the work; this is main() and the scripted runs).
set(CMAKE_AUTOMOC ON)
add_executable(rwpbench main.cpp scripted_run.cpp scripted_run.hpp)
target_link_libraries(rwpbench PRIVATE rwp_ui)
target_compile_definitions(rwpbench PRIVATE RWP_APP_VERSION_MAIN="${PROJECT_VERSION}")
rwp_set_warnings(rwpbench)
install(TARGETS rwpbench RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/resources/rwpbench.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/rwpbench.png DESTINATION share/icons/hicolor/256x256/apps)
