# edl_core: header-only math, time, random numbers and invariant checks.
# No DDS: model libraries may depend on it.
add_library(edl_core INTERFACE)
target_include_directories(edl_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_core INTERFACE Eigen3::Eigen)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(src)
endif()
