# rbfvol_image: PNG / OpenEXR / PFM / raw float output of rbfvol images
# (include/rbfvol_image.h). The only C++ in rbfvol, over OpenImageIO, whose
# CMake config is broken on Debian bookworm: found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_library(rbfvol_image STATIC image_write.cpp image_read.cpp commit_file.c)
target_include_directories(rbfvol_image PUBLIC ${PROJECT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rbfvol_image PRIVATE
                           RBF_IMAGE_VERSION_TEXT="${PROJECT_VERSION}")
set_target_properties(rbfvol_image PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(rbfvol_image PUBLIC rbfvol PRIVATE PkgConfig::OIIO)
