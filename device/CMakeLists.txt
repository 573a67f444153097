# device/: the host's side of the bench, one library per folder (folder = target = namespace):
#   recording/  rwp_recording  rwp::recording  samples, the CSV format, the recorder (added by the
#                                              top-level CMakeLists.txt: it builds without Qt too)
#   links/      rwp_links      rwp::links      the Link interface, transports, protocol session,
#                                              serial / simulated / replay links, the flasher
#   report/     rwp_report     rwp::report     the lab report of recordings (HTML + PDF, Qt Gui)
#   lab/        rwp_lab        rwp::lab        experiments: the file format, the runner, its report
# Dependencies, strictly downward: lab -> links -> recording -> core; lab -> report -> recording.
# Qt Core, SerialPort and Gui only (never Widgets): ui -> device -> core.
add_subdirectory(links)
add_subdirectory(report)
add_subdirectory(lab)
