# rwp_recording: device/'s Qt-free part. The recording format (csv_format.*, sample.hpp) and
# core/metrics applied to recordings (recording_metrics.*). Linked by rwp_device and rwpsim.
set(RWP_RECORDING_SOURCES
    ${CMAKE_SOURCE_DIR}/device/csv_format.cpp
    ${CMAKE_SOURCE_DIR}/device/recording_metrics.cpp)
add_library(rwp_recording STATIC ${RWP_RECORDING_SOURCES}
    ${CMAKE_SOURCE_DIR}/device/csv_format.hpp
    ${CMAKE_SOURCE_DIR}/device/recording_metrics.hpp
    ${CMAKE_SOURCE_DIR}/device/sample.hpp)
target_include_directories(rwp_recording PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rwp_recording PUBLIC rwp_core_protocol rwp_core_metrics)
rwp_set_warnings(rwp_recording)
add_library(rwp::recording ALIAS rwp_recording)
