# rwp_links (namespace rwp::links): the one Link interface the GUI sees and what implements it:
# byte transports, the protocol session, the serial, simulated and replay links, port discovery
# and diagnosis, the firmware image and flasher. The simulated link runs the firmware
# application (rwp_fw_app) in-process. Qt Core + Qt SerialPort.
set(CMAKE_AUTOMOC ON)
file(GLOB RWP_LINKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(rwp_links STATIC ${RWP_LINKS_SOURCES})
target_include_directories(rwp_links PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_links PUBLIC Qt6::Core Qt6::SerialPort rwp_recording rwp_core_protocol
    rwp_core_platform rwp_core_control rwp_core_sim rwp_core_model rwp_fw_app)
rwp_set_warnings(rwp_links)
add_library(rwp::links ALIAS rwp_links)
