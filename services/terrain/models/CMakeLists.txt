# edl_terrain_models: terrain height and normal sources (sphere, tangent plane,
# ESRI ASCII DEM) and an ordered fallback stack. Pure C++, no DDS.
add_library(edl_terrain_models STATIC
  src/sphere_terrain.cpp
  src/plane_terrain.cpp
  src/esri_ascii_dem.cpp
  src/terrain_stack.cpp)
target_include_directories(edl_terrain_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_terrain_models PUBLIC edl_core)
edl_target_defaults(edl_terrain_models)

edl_add_test(edl_terrain_test SOURCES test/terrain_test.cpp LIBS edl_terrain_models)
