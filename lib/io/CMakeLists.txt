# rbfvol_io: particle file readers and colour maps (static, C99). Included from
# lib/CMakeLists.txt with add_subdirectory(io); needs the core target rbfvol.
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # gzip-compressed inputs
find_package(BZip2 REQUIRED) # bzip2-compressed inputs
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

add_library(rbfvol_io STATIC
  io_error.c source.c lines.c tokens.c builder.c fields.c elements.c
  atom_names.c particle_data.c read_particles.c trajectory.c apply.c status_name.c
  read_xyz.c read_pdb.c read_mmcif.c cif_lexer.c read_lammps.c read_hdf5.c read_hdf5_pieces.c read_npy.c
  read_gro.c read_lammps_data.c read_dcd.c read_vasp.c read_trr.c read_xtc.c binary.c
  formats.c colormaps.c srgb.c select.c select_parse.c element_masses.c field_sample.c field_sample_shared.c auto_range.c
  read_rbfp.c range.c read_range.c topology.c topology_data.c read_psf.c read_prmtop.c read_netcdf.c periodic.c)
set_target_properties(rbfvol_io PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(rbfvol_io PRIVATE ${HDF5_C_DEFINITIONS})
target_include_directories(rbfvol_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
# AMBER NetCDF trajectories: optional (read_netcdf.c says so when missing).
pkg_check_modules(NETCDF IMPORTED_TARGET netcdf)
if(NETCDF_FOUND)
  target_compile_definitions(rbfvol_io PRIVATE RBFVOL_HAVE_NETCDF=1)
  target_link_libraries(rbfvol_io PRIVATE PkgConfig::NETCDF)
  message(STATUS "rbfvol_io: AMBER NetCDF through libnetcdf ${NETCDF_VERSION}")
else()
  message(STATUS "rbfvol_io: libnetcdf not found, AMBER NetCDF is not read")
endif()
target_link_libraries(rbfvol_io PUBLIC rbfvol PRIVATE ${HDF5_C_LIBRARIES} PkgConfig::CJSON
  ZLIB::ZLIB BZip2::BZip2 m)
