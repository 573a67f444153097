# rwp_lab (namespace rwp::lab): experiments. The experiment file (parsing, the plan and its
# limits), the runner that carries a plan out on any Link while recording, and the lab report of
# a run (on rwp_report, Qt Gui: for QTextDocument / QPdfWriter, never Widgets).
set(CMAKE_AUTOMOC ON)
file(GLOB RWP_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(rwp_lab STATIC ${RWP_LAB_SOURCES})
target_include_directories(rwp_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_lab PUBLIC Qt6::Core rwp_links rwp_recording rwp_report rwp_core_json rwp_core_platform
    rwp_core_sim rwp_core_model)
rwp_set_warnings(rwp_lab)
add_library(rwp::lab ALIAS rwp_lab)
