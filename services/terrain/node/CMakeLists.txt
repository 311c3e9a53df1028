# The configuration (parse -> TerrainServiceConfig), without DDS.
add_library(edl_terrain_config STATIC terrain_config.cpp)
edl_target_defaults(edl_terrain_config)
target_include_directories(edl_terrain_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_terrain_config PUBLIC edl_config edl_terrain_models edl_terrain_synth edl_terrain_server_config)

add_library(edl_terrain_node STATIC terrain_node.cpp)
edl_target_defaults(edl_terrain_node)
target_include_directories(edl_terrain_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_terrain_node PUBLIC edl_common edl_terrain_config edl_terrain_patch_message)
