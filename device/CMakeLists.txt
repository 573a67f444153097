# device/: the links (serial, simulated, replay), the protocol session, the recorder and the CSV
# format. The simulated link runs the firmware application (rwp_fw_app) in-process.
# Qt Core + Qt SerialPort only (never Widgets): ui -> device -> core.
set(CMAKE_AUTOMOC ON)

file(GLOB RWP_DEVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB RWP_DEVICE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
list(REMOVE_ITEM RWP_DEVICE_SOURCES ${RWP_RECORDING_SOURCES}) # in rwp_recording (Qt-free)
add_library(rwp_device STATIC ${RWP_DEVICE_SOURCES} ${RWP_DEVICE_HEADERS})
target_include_directories(rwp_device PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_device PUBLIC Qt6::Core Qt6::SerialPort rwp_recording rwp_core_protocol rwp_core_platform rwp_core_control
    rwp_core_sim rwp_core_model rwp_fw_app)
target_compile_definitions(rwp_device PRIVATE RWP_APP_VERSION="${PROJECT_VERSION}")
rwp_set_warnings(rwp_device)
add_library(rwp::device ALIAS rwp_device)

# the lab report (HTML + PDF): Qt Gui, no Widgets
add_subdirectory(report)

# the lab report of an experiment run (rwpctl, the GUI)
add_subdirectory(experiment_report)
