# The orchestrator library (validation, lockstep, recorder, summary), the
# orchestrator process and the `edl` command-line front end.
add_library(edl_orchestrator STATIC lib/scenario_check.cpp lib/orchestrator.cpp lib/in_process.cpp)
edl_target_defaults(edl_orchestrator)
target_include_directories(edl_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(edl_orchestrator PUBLIC edl_common edl_dynamics_node edl_environment_node edl_terrain_node
  edl_instruments_node edl_statemachine_node nlohmann_json::nlohmann_json)

add_executable(edl-orchestrator orchestrator_main.cpp)
edl_target_defaults(edl-orchestrator)
target_link_libraries(edl-orchestrator PRIVATE edl_orchestrator)

add_executable(edl edl_main.cpp)
edl_target_defaults(edl)
target_link_libraries(edl PRIVATE edl_orchestrator)
