# rwp_recording (namespace rwp::recording): what a recording is and how it is made. Added by the
# top-level CMakeLists.txt with or without Qt, because rwpsim writes and reads recordings with
# the same code as the recorder:
#   always (plain C++17): Sample, the parameter snapshot, the CSV format (csv_format: layout and
#     footer; csv_writer; csv_reader), the metrics of a recording, the GUI's sample store;
#   with Qt (Qt Core only): SampleBatch and the Recorder (a QObject with a writer thread).
# It knows nothing of links: device/links depends on it, never the other way round.
set(RWP_RECORDING_PLAIN
    csv_format.cpp csv_format.hpp csv_reader.cpp csv_reader.hpp csv_writer.cpp csv_writer.hpp
    param_table.cpp param_table.hpp recording_metrics.cpp recording_metrics.hpp
    sample.hpp sample_store.cpp sample_store.hpp)
set(RWP_RECORDING_QT recorder.cpp recorder.hpp recorder_writer.cpp sample_batch.cpp sample_batch.hpp)
if(RWP_BUILD_QT)
    set(CMAKE_AUTOMOC ON)
    add_library(rwp_recording STATIC ${RWP_RECORDING_PLAIN} ${RWP_RECORDING_QT})
    target_link_libraries(rwp_recording PUBLIC Qt6::Core rwp_core_platform)
    target_compile_definitions(rwp_recording PRIVATE RWP_APP_VERSION="${PROJECT_VERSION}")
else()
    add_library(rwp_recording STATIC ${RWP_RECORDING_PLAIN})
endif()
target_include_directories(rwp_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_recording PUBLIC rwp_core_protocol rwp_core_metrics rwp_core_model)
rwp_set_warnings(rwp_recording)
add_library(rwp::recording ALIAS rwp_recording)
