#!/bin/sh
# usage: test_installed_examples.sh BUILD_DIR EXAMPLES_DIR WORK_DIR
# Installs the built rbfvol into WORK_DIR/prefix (as a user would, with
# cmake --install), then builds and runs examples/ against that copy three
# ways: find_package with the shared libraries, find_package with the static
# libraries (rbfvol_USE_STATIC_LIBS), and plain cc with pkg-config. Nothing
# from the build or source tree is on the include or library path.
set -eu
BUILD=$1 EXAMPLES=$2 WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
PREFIX=$WORK/prefix
step() { echo "== $*"; }

step "install into $PREFIX"
cmake --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log"
for f in include/rbfvol.h include/rbfvol_io.h include/rbfvol_version.h \
         lib/librbfvol.a lib/librbfvol.so lib/librbfvol_io.a lib/librbfvol_io.so \
         lib/cmake/rbfvol/rbfvolConfig.cmake lib/cmake/rbfvol/rbfvolConfigVersion.cmake \
         lib/pkgconfig/rbfvol.pc lib/pkgconfig/rbfvol-io.pc; do
  [ -e "$PREFIX/$f" ] || { echo "FAIL: not installed: $f"; exit 1; }
done

for kind in shared static; do
  static=OFF
  [ $kind = static ] && static=ON
  step "find_package(rbfvol), $kind libraries"
  cmake -S "$EXAMPLES" -B "$WORK/build-$kind" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$PREFIX" -Drbfvol_USE_STATIC_LIBS=$static > "$WORK/configure-$kind.log" ||
    { cat "$WORK/configure-$kind.log"; exit 1; }
  cmake --build "$WORK/build-$kind" > "$WORK/build-$kind.log" 2>&1 ||
    { cat "$WORK/build-$kind.log"; exit 1; }
  exe=$WORK/build-$kind/render_cloud
  # shared: loads the installed librbfvol.so; static: needs no librbfvol.so at all
  if [ $kind = shared ]; then
    ldd "$exe" | grep -q "$PREFIX/lib/librbfvol.so" ||
      { echo "FAIL: $kind example does not load the installed librbfvol.so"; ldd "$exe"; exit 1; }
  elif ldd "$exe" | grep -q librbfvol; then
    echo "FAIL: static example loads a shared rbfvol"; ldd "$exe"; exit 1
  fi
  "$exe"
done

step "pkg-config rbfvol, shared library"
PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig
export PKG_CONFIG_PATH
[ "$(pkg-config --modversion rbfvol)" = "$(sed -n 's/^#define RBFVOL_VERSION_STRING "\(.*\)"/\1/p' "$PREFIX/include/rbfvol_version.h")" ] ||
  { echo "FAIL: pkg-config version differs from rbfvol_version.h"; exit 1; }
pkg-config --exists rbfvol-io || { echo "FAIL: rbfvol-io.pc unusable"; exit 1; }
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror "$EXAMPLES/render_cloud.c" -o "$WORK/render_cloud_pc" \
   $(pkg-config --cflags --libs rbfvol)
LD_LIBRARY_PATH=$PREFIX/lib "$WORK/render_cloud_pc"
echo "ok: examples built and ran against the installed package"
