# rbfvol as a library others build against: the generated version header, the
# shared libraries (built from the static libraries' objects, with every symbol
# not declared in the public headers hidden), and what `cmake --install`
# installs: headers, static and shared libraries, the CMake package
# (find_package(rbfvol) -> rbfvol::rbfvol, rbfvol::io, rbfvol::image and, when
# MPI was found, rbfvol::mpi) and
# pkg-config files.
# Included from the top CMakeLists.txt after the library targets exist.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- version --------------------------------------------------------------
configure_file(${PROJECT_SOURCE_DIR}/cmake/rbfvol_version.h.in
               ${PROJECT_BINARY_DIR}/include/rbfvol_version.h @ONLY)
target_sources(rbfvol PRIVATE ${PROJECT_SOURCE_DIR}/lib/runtime/version.c)
target_include_directories(rbfvol PUBLIC ${PROJECT_BINARY_DIR}/include)

# ---- shared libraries -----------------------------------------------------
# The public headers wrap their declarations in visibility(default); all else
# is compiled hidden, so the shared libraries export exactly the public API
# (tests/package/check_exports.sh checks it).
set(RBFVOL_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set(RBFVOL_LIBRARIES rbfvol)   # static targets that get a shared twin
foreach(lib rbfvol_io rbfvol_image rbfvol_mpi)
  if(TARGET ${lib})
    list(APPEND RBFVOL_LIBRARIES ${lib})
  endif()
endforeach()
foreach(lib ${RBFVOL_LIBRARIES})
  set_target_properties(${lib} PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
  add_library(${lib}_shared SHARED $<TARGET_OBJECTS:${lib}>)
  set_target_properties(${lib}_shared PROPERTIES OUTPUT_NAME ${lib}
                        VERSION ${PROJECT_VERSION} SOVERSION ${RBFVOL_SOVERSION})
endforeach()
# The dependencies are those of the static targets (lib/CMakeLists.txt,
# lib/io/CMakeLists.txt, found again here as imported targets are local to the
# directory that finds them). --no-undefined: a dependency missing here fails
# the link now, not an embedder's link later.
target_link_libraries(rbfvol_shared PRIVATE embree Threads::Threads m)
if(TARGET rbfvol_io)
  find_package(HDF5 REQUIRED COMPONENTS C)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(RBFVOL_PKG_CJSON REQUIRED IMPORTED_TARGET libcjson)
  find_package(ZLIB REQUIRED)
  find_package(BZip2 REQUIRED)
  target_link_libraries(rbfvol_io_shared PRIVATE rbfvol_shared ${HDF5_C_LIBRARIES}
                        PkgConfig::RBFVOL_PKG_CJSON ZLIB::ZLIB BZip2::BZip2 m)
  pkg_check_modules(RBFVOL_PKG_NETCDF QUIET IMPORTED_TARGET netcdf) # as lib/io/CMakeLists.txt
  if(RBFVOL_PKG_NETCDF_FOUND)
    target_link_libraries(rbfvol_io_shared PRIVATE PkgConfig::RBFVOL_PKG_NETCDF)
  endif()
endif()
if(TARGET rbfvol_image)
  pkg_check_modules(RBFVOL_PKG_OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  target_link_libraries(rbfvol_image_shared PRIVATE rbfvol_shared PkgConfig::RBFVOL_PKG_OIIO)
endif()
if(TARGET rbfvol_mpi)
  target_link_libraries(rbfvol_mpi_shared PRIVATE rbfvol_shared MPI::MPI_C m)
endif()
if(NOT RBFVOL_SANITIZE) # the sanitizer runtimes resolve at load time
  foreach(lib ${RBFVOL_LIBRARIES})
    target_link_options(${lib}_shared PRIVATE -Wl,--no-undefined)
  endforeach()
endif()

# ---- install --------------------------------------------------------------
set(RBFVOL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rbfvol)
set(RBFVOL_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
set(RBFVOL_INSTALLED_TARGETS)
foreach(lib ${RBFVOL_LIBRARIES})
  list(APPEND RBFVOL_INSTALLED_TARGETS ${lib} ${lib}_shared)
endforeach()
install(TARGETS ${RBFVOL_INSTALLED_TARGETS}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/rbfvol.h
              ${PROJECT_BINARY_DIR}/include/rbfvol_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/docs/conventions.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
foreach(part io image mpi)
  if(TARGET rbfvol_${part})
    install(FILES ${PROJECT_SOURCE_DIR}/include/rbfvol_${part}.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
foreach(tool rbfrender rbfrender-mpi rbfbench rbfload rbfview)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

if(TARGET rbfvol_mpi) # rbfvolConfig.cmake defines rbfvol::mpi only if built
  set(RBFVOL_HAVE_MPI ON)
else()
  set(RBFVOL_HAVE_MPI OFF)
endif()
# The static rbfvol_io needs libnetcdf when it was built with it (AMBER NetCDF).
if(TARGET rbfvol_io AND RBFVOL_PKG_NETCDF_FOUND)
  set(RBFVOL_HAVE_NETCDF ON)
  set(RBFVOL_IO_PC_NETCDF " netcdf")
else()
  set(RBFVOL_HAVE_NETCDF OFF)
  set(RBFVOL_IO_PC_NETCDF "")
endif()
if(TARGET rbfvol_image) # rbfvolConfig.cmake defines rbfvol::image only if built
  set(RBFVOL_HAVE_IMAGE ON)
else()
  set(RBFVOL_HAVE_IMAGE OFF)
endif()
# CMake package: imported targets written by hand (cmake/rbfvolConfig.cmake.in)
# with paths relative to the installed file, so the prefix can move.
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rbfvolConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/rbfvolConfig.cmake
  INSTALL_DESTINATION ${RBFVOL_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/rbfvolConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/rbfvolConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/rbfvolConfigVersion.cmake
        DESTINATION ${RBFVOL_CMAKE_DIR})

# pkg-config: prefix found from the .pc file's own place (relocatable).
file(RELATIVE_PATH RBFVOL_PC_TO_PREFIX /prefix/${RBFVOL_PKGCONFIG_DIR} /prefix)
set(RBFVOL_PC_FILES rbfvol rbfvol-io)
if(TARGET rbfvol_mpi)
  list(APPEND RBFVOL_PC_FILES rbfvol-mpi)
endif()
if(TARGET rbfvol_image)
  list(APPEND RBFVOL_PC_FILES rbfvol-image)
endif()
foreach(pc ${RBFVOL_PC_FILES})
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc DESTINATION ${RBFVOL_PKGCONFIG_DIR})
endforeach()

# ---- tests of the package -------------------------------------------------
if(RBFVOL_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/package ${PROJECT_BINARY_DIR}/tests/package)
  if(TARGET rbfvol_image)
    add_subdirectory(${PROJECT_SOURCE_DIR}/tests/image ${PROJECT_BINARY_DIR}/tests/image)
  endif()
endif()
