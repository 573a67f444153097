# rwp_experiment_report: the lab report of an experiment run (experiment_report.hpp), on the
# report writer (rwp_report, Qt Gui) and the experiment runner (rwp_device). Never Widgets.
add_library(rwp_experiment_report STATIC experiment_report.cpp experiment_report.hpp)
target_include_directories(rwp_experiment_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_experiment_report PUBLIC rwp_device rwp_report)
rwp_set_warnings(rwp_experiment_report)
