# core/: plain C++17 + Eigen. No Qt, no Arduino, no I/O in the real-time parts.
# One static (or header-only) target per component, aggregated as rwp::core:
#   model/     MCU-safe, header-only        -> rwp_core_model
#   control/   MCU-safe (no heap/exceptions) -> rwp_core_control
#   protocol/  MCU-safe                      -> rwp_core_protocol
#   runtime/   MCU-safe: the per-tick control step and the parameter set -> its configuration -> rwp_core_runtime
#   json/      host-only: the JSON reader (scenarios, experiments) -> rwp_core_json
#   sim/       plant is MCU-safe; simulator, scenarios are host-only -> rwp_core_sim
#   design/    host-only, may allocate       -> rwp_core_design
#   metrics/   host-only, no Eigen needed    -> rwp_core_metrics
#   platform/  host-only: executable location, data folder, fsync (POSIX and Windows) -> rwp_core_platform
# The firmware builds compile the MCU-safe sources of these folders themselves.

function(rwp_core_component name)
    cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
    file(GLOB hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.hpp)
    set(target rwp_core_${name})
    if(srcs)
        add_library(${target} STATIC ${srcs} ${hdrs})
        target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
        target_link_libraries(${target} PUBLIC Eigen3::Eigen ${ARG_DEPS})
        target_compile_definitions(${target} PUBLIC RWP_REAL_TYPE=${RWP_REAL}
            RWP_VERSION_STRING="${PROJECT_VERSION}")
        rwp_set_warnings(${target})
    else()
        add_library(${target} INTERFACE ${hdrs})
        target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
        target_link_libraries(${target} INTERFACE Eigen3::Eigen ${ARG_DEPS})
        target_compile_definitions(${target} INTERFACE RWP_REAL_TYPE=${RWP_REAL}
            RWP_VERSION_STRING="${PROJECT_VERSION}")
    endif()
    add_library(rwp::core_${name} ALIAS ${target})
endfunction()

rwp_core_component(model)
rwp_core_component(design DEPS rwp_core_model rwp_core_control)
rwp_core_component(control DEPS rwp_core_model)
rwp_core_component(protocol) # the wire layer needs no control law
rwp_core_component(runtime DEPS rwp_core_control rwp_core_protocol rwp_core_model) # MCU-safe: the firmware's control step and its configuration
rwp_core_component(json) # host only: the JSON reader of scenarios, experiments and lab files
rwp_core_component(sim DEPS rwp_core_runtime rwp_core_control rwp_core_design rwp_core_protocol rwp_core_json)
rwp_core_component(metrics) # host only: per-pulse metrics (docs/metrics.md)
rwp_core_component(platform) # host only: where the program and its data files are

add_library(rwp_core INTERFACE)
target_link_libraries(rwp_core INTERFACE rwp_core_model rwp_core_design rwp_core_control
    rwp_core_protocol rwp_core_runtime rwp_core_json rwp_core_sim rwp_core_metrics rwp_core_platform)
add_library(rwp::core ALIAS rwp_core)
