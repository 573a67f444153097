# rwpbench: the lab-bench GUI (ui/ does the work; this is main() and the scripted runs).
set(CMAKE_AUTOMOC ON)
add_executable(rwpbench main.cpp scripted_run.cpp scripted_run.hpp)
target_link_libraries(rwpbench PRIVATE rwp_ui)
target_compile_definitions(rwpbench PRIVATE RWP_APP_VERSION_MAIN="${PROJECT_VERSION}")
rwp_set_warnings(rwpbench)
add_dependencies(rwpbench rwp_data) # labs, guide, translations, scenarios (<build>/share/rwp-bench)
install(TARGETS rwpbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the desktop entry, icons and the rest of the package: cmake/RwpPackage.cmake
