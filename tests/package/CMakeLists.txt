# Tests of rbfvol as an installed library: the version, the shared libraries'
# exported symbols against the public headers, and the examples built against
# an installed copy. Added from cmake/rbfvol_package.cmake.
find_package(cmocka REQUIRED)

add_executable(test_package_version test_version.c)
target_include_directories(test_package_version PRIVATE ${CMOCKA_INCLUDE_DIR})
target_compile_definitions(test_package_version PRIVATE
  RBFVOL_PROJECT_VERSION="${PROJECT_VERSION}")
target_link_libraries(test_package_version PRIVATE rbfvol ${CMOCKA_LIBRARIES})
add_test(NAME package.version COMMAND test_package_version)

# Each shared library exports exactly the functions its public header declares.
add_test(NAME package.exports.rbfvol
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${CMAKE_C_COMPILER} ${CMAKE_NM}
          $<TARGET_FILE:rbfvol_shared> ${PROJECT_SOURCE_DIR}/include/rbfvol.h)
foreach(part io image)
  if(TARGET rbfvol_${part}_shared)
    add_test(NAME package.exports.${part}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${CMAKE_C_COMPILER} ${CMAKE_NM}
              $<TARGET_FILE:rbfvol_${part}_shared> ${PROJECT_SOURCE_DIR}/include/rbfvol_${part}.h)
  endif()
endforeach()
if(TARGET rbfvol_mpi_shared) # rbfvol_mpi.h includes mpi.h: preprocess it with the MPI wrapper
  add_test(NAME package.exports.mpi
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${MPI_C_COMPILER} ${CMAKE_NM}
            $<TARGET_FILE:rbfvol_mpi_shared> ${PROJECT_SOURCE_DIR}/include/rbfvol_mpi.h)
endif()

# The house rules of docs/architecture.md, read from the sources: file and function
# lengths in lib/ and tools/, program folders of 12 files at most, no include or
# call cycle among the files of lib/ or tools/.
add_test(NAME package.house_rules
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_house.py ${PROJECT_SOURCE_DIR})

# What users read (README, docs/, public headers, tools, examples) names no
# notes outside the repository and no issue numbers.
add_test(NAME package.user_facing_references
  COMMAND sh ${PROJECT_SOURCE_DIR}/.ci/check_user_facing.sh ${PROJECT_SOURCE_DIR})

# Install into a temporary prefix, build examples/ with find_package (shared
# and static) and with pkg-config, run them. Not under the sanitizers: the
# examples are plain builds and cannot link instrumented static libraries.
if(NOT RBFVOL_SANITIZE AND TARGET rbfvol_io_shared AND TARGET rbfvol_image_shared)
  add_test(NAME package.installed_examples
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_installed_examples.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/installed)
  set_tests_properties(package.installed_examples PROPERTIES TIMEOUT 600)
endif()
