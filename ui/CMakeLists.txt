# ui/: the rwpbench main window and its widgets (Qt Widgets + QCustomPlot).
# Dependencies strictly downward: ui -> device (links, recording, lab, report) -> core. Never QSerialPort here.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# SVG export needs Qt Svg (Debian: qt6-svg-dev); without it PNG and PDF remain.
find_package(Qt6 QUIET COMPONENTS Svg)

# rwp_ui_core: the Widgets-free part (Qt Core/Gui only): the session (link, recorder, plot
# history), the run summary, units and words. Its tests do not link Qt Widgets.
set(RWP_UI_CORE_NAMES app_options language param_words plain_words plot_history run_summary session units)
set(RWP_UI_CORE_SOURCES)
foreach(n IN LISTS RWP_UI_CORE_NAMES)
    list(APPEND RWP_UI_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${n}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${n}.hpp)
endforeach()
add_library(rwp_ui_core STATIC ${RWP_UI_CORE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/palette.hpp)
target_include_directories(rwp_ui_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_ui_core PUBLIC Qt6::Core Qt6::Gui rwp_links rwp_recording)
target_compile_definitions(rwp_ui_core PRIVATE RWP_APP_VERSION="${PROJECT_VERSION}")
rwp_set_warnings(rwp_ui_core)
add_library(rwp::ui_core ALIAS rwp_ui_core)

# rwp_ui: the widgets.
file(GLOB RWP_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB RWP_UI_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
list(REMOVE_ITEM RWP_UI_SOURCES ${RWP_UI_CORE_SOURCES})
list(REMOVE_ITEM RWP_UI_HEADERS ${RWP_UI_CORE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/palette.hpp)
add_library(rwp_ui STATIC ${RWP_UI_SOURCES} ${RWP_UI_HEADERS}
    ${PROJECT_SOURCE_DIR}/resources/rwpbench.qrc)
target_include_directories(rwp_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rwp_ui PUBLIC rwp_ui_core Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6
    rwp_links rwp_lab rwp_core_design rwp_report)
if(TARGET Qt6::Svg)
    target_link_libraries(rwp_ui PUBLIC Qt6::Svg)
    target_compile_definitions(rwp_ui PRIVATE RWP_HAVE_QT_SVG=1)
endif()
target_compile_definitions(rwp_ui PRIVATE RWP_APP_VERSION="${PROJECT_VERSION}")
rwp_set_warnings(rwp_ui)

# Translations (docs/gui.md "Translating"): resources/translations/*.ts compiled by lrelease
# (Debian qt6-l10n-tools; the CMake part is in qt6-tools-dev). tools/translations.py update
# refreshes the .ts from the sources; the test ui_translations fails if it is out of date or
# unfinished. The .qm files go to the data folder's translations/ (ui/language.cpp loads them).
find_package(Qt6 REQUIRED COMPONENTS LinguistTools)
set(RWP_TS_FILES ${PROJECT_SOURCE_DIR}/resources/translations/rwpbench_pt_BR.ts CACHE INTERNAL "")
qt_add_lrelease(rwp_ui TS_FILES ${RWP_TS_FILES} QM_FILES_OUTPUT_VARIABLE RWP_QM_FILES)
# ... into the data folder's translations/ (staged in the build tree, installed with the rest).
rwp_add_data(translations FILES ${RWP_QM_FILES} DEPENDS rwp_ui_lrelease)
add_library(rwp::ui ALIAS rwp_ui)
