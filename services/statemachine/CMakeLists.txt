# Pure model libraries (no DDS) and their unit tests; the node; the process.
add_subdirectory(models)
add_subdirectory(node)
add_executable(edl-statemachine main.cpp)
edl_target_defaults(edl-statemachine)
target_link_libraries(edl-statemachine PRIVATE edl_statemachine_node)
