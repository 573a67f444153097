# rwp_report: the lab report (device/report/report.hpp). Qt Gui for QTextDocument/QPdfWriter,
# never Widgets.
add_library(rwp_report STATIC report.cpp report.hpp figure.cpp figure.hpp)
target_include_directories(rwp_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_report PUBLIC rwp_recording rwp_core_platform Qt6::Core Qt6::Gui)
rwp_set_warnings(rwp_report)
add_library(rwp::report ALIAS rwp_report)
