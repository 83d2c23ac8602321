# rbfview: an SDL2 window over rbfvol, built when SDL2 is found
# (Debian libsdl2-dev, installed by tools/setup.sh). Included from
# tools/CMakeLists.txt; tests in tests/viewer.
pkg_check_modules(SDL2 IMPORTED_TARGET sdl2)
if(SDL2_FOUND)
  add_executable(rbfview
    rbfview.c rbfview_actions.c rbfview_load.c rbfview_script.c rbfview_render.c rbfview_orbit.c
    rbfview_font.c)
  target_link_libraries(rbfview PRIVATE rbftools rbfvol PkgConfig::SDL2 Threads::Threads m)
else()
  message(STATUS "rbfview: SDL2 not found (libsdl2-dev), not built")
endif()
