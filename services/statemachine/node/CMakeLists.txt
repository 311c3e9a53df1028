# The live picture: DOT rendered to SVG with the Graphviz library (Debian
# libgraphviz-dev; the `dot` layout and SVG plugins come with graphviz).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
add_library(edl_statemachine_picture STATIC picture.cpp)
edl_target_defaults(edl_statemachine_picture)
target_include_directories(edl_statemachine_picture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_statemachine_picture PUBLIC PkgConfig::GRAPHVIZ Threads::Threads)

# The configuration (parse -> StatemachineConfig), without DDS.
add_library(edl_statemachine_config STATIC statemachine_config.cpp)
edl_target_defaults(edl_statemachine_config)
target_include_directories(edl_statemachine_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_statemachine_config PUBLIC edl_config edl_statemachine_engine)

add_library(edl_statemachine_node STATIC statemachine_node.cpp)
edl_target_defaults(edl_statemachine_node)
target_include_directories(edl_statemachine_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_statemachine_node PUBLIC edl_common edl_statemachine_config edl_statemachine_picture)

edl_add_test(edl_sm_node_test
  SOURCES test/picture_test.cpp test/statemachine_config_test.cpp
  LIBS edl_statemachine_node)
target_compile_definitions(edl_sm_node_test PRIVATE EDL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
