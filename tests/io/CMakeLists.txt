# CMocka tests of rbfvol_io, one executable per file, registered with CTest.
find_package(cmocka REQUIRED) # sets CMOCKA_LIBRARIES and CMOCKA_INCLUDE_DIR
find_package(HDF5 REQUIRED COMPONENTS C) # test_io_hdf5 writes its own snapshots

foreach(name xyz pdb lammps npy hdf5 colormaps samples trajectory gro_data double attribute
    formats dcd vasp trr xtc select virtual_sites lammps_masses last_error auto_range rbfp range phi_shared)
  add_executable(test_io_${name} test_io_${name}.c)
  target_include_directories(test_io_${name} PRIVATE ${CMOCKA_INCLUDE_DIR})
  target_link_libraries(test_io_${name} PRIVATE rbfvol_io ${CMOCKA_LIBRARIES} m)
  target_compile_definitions(test_io_${name} PRIVATE
    IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME io_${name} COMMAND test_io_${name})
endforeach()
find_package(ZLIB REQUIRED) # test_io_rbfp writes a gzip-compressed file
target_link_libraries(test_io_rbfp PRIVATE ZLIB::ZLIB)
foreach(t test_io_hdf5 test_io_double test_io_range) # these write their own HDF5 files
  target_include_directories(${t} PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(${t} PRIVATE ${HDF5_C_DEFINITIONS})
  target_link_libraries(${t} PRIVATE ${HDF5_C_LIBRARIES})
endforeach()
# libhdf5 leaks some of its own state when it gives up on a corrupt file (the
# byte-flip test makes it do so): suppressed by library name, as for the fuzzers.
set_tests_properties(io_hdf5 PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/fuzz/lsan.supp")

# Topology + trajectory against MDAnalysis: the truth is written at test time from
# MDAnalysisTests' files (not committed); without MDAnalysis the test is skipped (77).
find_package(Python3 COMPONENTS Interpreter)
add_executable(test_io_topology test_io_topology.c)
target_include_directories(test_io_topology PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_io_topology PRIVATE rbfvol_io ${CMOCKA_LIBRARIES} m)
target_compile_definitions(test_io_topology PRIVATE IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(Python3_Interpreter_FOUND)
  set(topology_truth ${CMAKE_CURRENT_BINARY_DIR}/topology_truth/topology.truth)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/topology_truth)
  add_test(NAME io_topology COMMAND sh -c
    "\"$1\" \"$2\" \"$3\" && \"$4\" \"$3\"" sh ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/data/dump_mda_topology.py ${topology_truth}
    $<TARGET_FILE:test_io_topology>)
  set_tests_properties(io_topology PROPERTIES SKIP_RETURN_CODE 77)
endif()

# mmCIF against MDAnalysis' read of the PDB twins MDAnalysisTests ships (written at
# test time by dump_mda_mmcif.py); without MDAnalysis the test is skipped (77).
add_executable(test_io_mmcif test_io_mmcif.c)
target_include_directories(test_io_mmcif PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_io_mmcif PRIVATE rbfvol_io ${CMOCKA_LIBRARIES} m)
target_compile_definitions(test_io_mmcif PRIVATE IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(Python3_Interpreter_FOUND)
  set(mmcif_truth ${CMAKE_CURRENT_BINARY_DIR}/mmcif_truth.txt)
  add_test(NAME io_mmcif COMMAND sh -c
    "\"$1\" \"$2\" \"$3\" && \"$4\" \"$3\"" sh ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/data/dump_mda_mmcif.py ${mmcif_truth}
    $<TARGET_FILE:test_io_mmcif>)
  set_tests_properties(io_mmcif PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Multi-file snapshots written at test time with h5py (write_snapshot_pieces.py) against
# h5py's concatenation of the pieces; without h5py the test is skipped (77).
add_executable(test_io_hdf5_pieces test_io_hdf5_pieces.c)
target_include_directories(test_io_hdf5_pieces PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_io_hdf5_pieces PRIVATE rbfvol_io ${CMOCKA_LIBRARIES} m)
target_compile_definitions(test_io_hdf5_pieces PRIVATE IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(Python3_Interpreter_FOUND)
  set(pieces_dir ${CMAKE_CURRENT_BINARY_DIR}/snapshot_pieces)
  add_test(NAME io_hdf5_pieces COMMAND sh -c
    "\"$1\" \"$2\" \"$3\" && \"$4\" \"$3\"" sh ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/data/write_snapshot_pieces.py ${pieces_dir}
    $<TARGET_FILE:test_io_hdf5_pieces>)
  set_tests_properties(io_hdf5_pieces PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/fuzz/lsan.supp")
endif()

# Periodic cells, wrap and images against ASE and MDAnalysis: the truth is written at
# test time (tests/io/data/dump_cells.py, with files ASE writes beside it); skipped (77)
# without ASE or MDAnalysis.
add_executable(test_io_periodic test_io_periodic.c)
target_include_directories(test_io_periodic PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_io_periodic PRIVATE rbfvol_io ${CMOCKA_LIBRARIES} m)
target_compile_definitions(test_io_periodic PRIVATE IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(Python3_Interpreter_FOUND)
  set(cells_truth ${CMAKE_CURRENT_BINARY_DIR}/cells_truth/cells.truth)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cells_truth)
  add_test(NAME io_periodic COMMAND sh -c
    "\"$1\" \"$2\" \"$3\" && \"$4\" \"$3\"" sh ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/data/dump_cells.py ${cells_truth}
    $<TARGET_FILE:test_io_periodic>)
  set_tests_properties(io_periodic PROPERTIES SKIP_RETURN_CODE 77)
endif()
