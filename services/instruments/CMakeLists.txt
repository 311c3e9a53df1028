# Pure model libraries (no DDS) and their unit tests; the node; the process.
add_subdirectory(models)
add_subdirectory(node)
add_executable(edl-instruments main.cpp)
edl_target_defaults(edl-instruments)
target_link_libraries(edl-instruments PRIVATE edl_instruments_node)
