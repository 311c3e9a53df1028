# Pure model libraries (no DDS) and their unit tests.
add_subdirectory(models)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
