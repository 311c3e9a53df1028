# edl_altimeter: radar altimeter measurement model. Pure C++, no DDS.
add_library(edl_altimeter STATIC src/altimeter.cpp)
target_include_directories(edl_altimeter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_altimeter PUBLIC edl_core)
edl_target_defaults(edl_altimeter)

edl_add_test(edl_altimeter_test SOURCES test/altimeter_test.cpp LIBS edl_altimeter)
