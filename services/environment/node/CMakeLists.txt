# The configuration (parse -> EnvironmentConfig), without DDS.
add_library(edl_environment_config STATIC environment_config.cpp)
edl_target_defaults(edl_environment_config)
target_include_directories(edl_environment_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_environment_config PUBLIC edl_config edl_atmosphere)

add_library(edl_environment_node STATIC environment_node.cpp)
edl_target_defaults(edl_environment_node)
target_include_directories(edl_environment_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edl_environment_node PUBLIC edl_common edl_environment_config)

edl_add_test(edl_environment_config_test SOURCES test/environment_config_test.cpp LIBS edl_environment_node)
target_compile_definitions(edl_environment_config_test PRIVATE
  EDL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
