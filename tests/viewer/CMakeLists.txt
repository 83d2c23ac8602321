# rbfview under Xvfb (xvfb-run, installed by tools/scripts/setup.sh): scripted sessions
# whose screenshot must equal rbfrender's offline render of the saved scene,
# and a session that resizes, switches files and quits mid-render.

# That its files call each other one way only is checked with every other folder's
# (tests/package/check_house.py).

if(NOT TARGET rbfview OR NOT TARGET rbfrender)
  return()
endif()
add_test(NAME viewer_script
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfview.sh $<TARGET_FILE:rbfview>
          $<TARGET_FILE:rbfrender> ${PROJECT_SOURCE_DIR}/tests/io/data
          ${CMAKE_CURRENT_BINARY_DIR}/viewer_script)
# SDL's software renderer and window framebuffer: no Mesa GL driver is loaded,
# whose unloading before LeakSanitizer runs left unresolvable frames in the
# ASan run; lsan.supp covers libdbus, which SDL never shuts down.
set_tests_properties(viewer_script PROPERTIES ENVIRONMENT
  "SDL_RENDER_DRIVER=software;SDL_FRAMEBUFFER_ACCELERATION=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# The camera control alone (no window): closed-form geometry.
find_package(cmocka REQUIRED)
add_executable(test_viewer_orbit test_orbit.c ${PROJECT_SOURCE_DIR}/tools/rbfview/rbfview_orbit.c)
target_include_directories(test_viewer_orbit PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tools/common ${PROJECT_SOURCE_DIR}/tools/rbfview)
target_link_libraries(test_viewer_orbit PRIVATE rbfvol ${CMOCKA_LIBRARIES} m)
add_test(NAME viewer_orbit COMMAND test_viewer_orbit)
