# edl_terrain_server: the instrument terrain server (Oracle, scheduler, patch
# buffers in POSIX shared memory, a generator that samples a TerrainSource, a
# crater-field stand-in surface). Pure C++, no DDS; the instruments link it
# for the reader side of the buffers.
add_library(edl_terrain_server STATIC
  src/tiling.cpp
  src/sampled_generator.cpp
  src/patch_buffer.cpp
  src/oracle.cpp
  src/nominal.cpp
  src/terrain_server.cpp)
target_include_directories(edl_terrain_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_terrain_server PUBLIC edl_terrain_models Threads::Threads)
edl_target_defaults(edl_terrain_server)

edl_add_test(edl_terrain_server_test
  SOURCES test/oracle_test.cpp test/nominal_test.cpp test/patch_buffer_test.cpp test/tiling_test.cpp
  LIBS edl_terrain_server)

# The scenario keys of the server and the messages of its DDS transport
# (shared by the terrain and instruments nodes).
# terrain.server parsed (no DDS), and the TerrainPatch message conversions
# (the IDL types of the DDS transport).
add_library(edl_terrain_server_config STATIC src/server_config.cpp)
target_link_libraries(edl_terrain_server_config PUBLIC edl_terrain_server edl_config)
edl_target_defaults(edl_terrain_server_config)
add_library(edl_terrain_patch_message STATIC src/patch_message.cpp)
target_link_libraries(edl_terrain_patch_message PUBLIC edl_terrain_server edl_idl)
edl_target_defaults(edl_terrain_patch_message)
