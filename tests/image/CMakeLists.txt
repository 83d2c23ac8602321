# Tests of rbfvol_image (include/rbfvol_image.h): every format read back, and
# every kind of failed write. Added from cmake/rbfvol_package.cmake.
find_package(cmocka REQUIRED)

foreach(name write failures last_error)
  add_executable(test_image_${name} test_image_${name}.c)
  target_include_directories(test_image_${name} PRIVATE ${CMOCKA_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/image)
  target_link_libraries(test_image_${name} PRIVATE rbfvol_image ${CMOCKA_LIBRARIES})
  add_test(NAME image.${name} COMMAND test_image_${name})
endforeach()

if(TARGET rbfrender)
  add_test(NAME image.rbfrender_write_failure
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfrender_write_failure.sh
            $<TARGET_FILE:rbfrender> ${CMAKE_CURRENT_BINARY_DIR}/rbfrender_write_failure)
endif()
