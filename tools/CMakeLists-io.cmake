# rbfload (particle loader / benchmark helper). Include from tools/CMakeLists.txt:
#   include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-io.cmake)
add_executable(rbfload ${CMAKE_CURRENT_LIST_DIR}/rbfload.c)
set_target_properties(rbfload PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(rbfload PRIVATE rbftools rbfvol_io)
