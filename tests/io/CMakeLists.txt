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
