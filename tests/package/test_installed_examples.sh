#!/bin/sh
# usage: test_installed_examples.sh BUILD_DIR EXAMPLES_DIR WORK_DIR
# Installs the built rbfvol into WORK_DIR/prefix (as a user would, with
# cmake --install), then builds and runs examples/ against that copy three
# ways: find_package with the shared libraries, find_package with the static
# libraries (rbfvol_USE_STATIC_LIBS), and plain cc with pkg-config. Nothing
# from the build or source tree is on the include or library path.
set -eu
BUILD=$1 EXAMPLES=$2 WORK=$3
DATA=$EXAMPLES/../tests/io/data/si8.xyz   # a small particle file for render_file
rm -rf "$WORK"
mkdir -p "$WORK"
PREFIX=$WORK/prefix
step() { echo "== $*"; }

step "install into $PREFIX"
cmake --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log"
for f in include/rbfvol.h include/rbfvol_io.h include/rbfvol_image.h include/rbfvol_version.h \
         lib/librbfvol.a lib/librbfvol.so lib/librbfvol_io.a lib/librbfvol_io.so \
         lib/librbfvol_image.a lib/librbfvol_image.so \
         lib/cmake/rbfvol/rbfvolConfig.cmake lib/cmake/rbfvol/rbfvolConfigVersion.cmake \
         lib/pkgconfig/rbfvol.pc lib/pkgconfig/rbfvol-io.pc lib/pkgconfig/rbfvol-image.pc; do
  [ -e "$PREFIX/$f" ] || { echo "FAIL: not installed: $f"; exit 1; }
done
# Every tool this build made is installed (rbfview only where SDL2 was found).
for tool in rbfrender rbfbench rbfload rbfview; do
  if [ -x "$BUILD/tools/$tool" ] && [ ! -x "$PREFIX/bin/$tool" ]; then
    echo "FAIL: $tool was built but not installed"; exit 1
  fi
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
  for exe in "$WORK/build-$kind/render_cloud" "$WORK/build-$kind/render_file"; do
    # shared: loads the installed libraries; static: needs no shared rbfvol at all
    if [ $kind = shared ]; then
      ldd "$exe" | grep -q "$PREFIX/lib/librbfvol.so" ||
        { echo "FAIL: $exe does not load the installed librbfvol.so"; ldd "$exe"; exit 1; }
    elif ldd "$exe" | grep -q librbfvol; then
      echo "FAIL: static $exe loads a shared rbfvol"; ldd "$exe"; exit 1
    fi
  done
  "$WORK/build-$kind/render_cloud" "$WORK/cloud-$kind.png"
  # rbfvol::mpi, when this build has librbfvol_mpi: the example on 2 ranks
  if [ -e "$PREFIX/include/rbfvol_mpi.h" ]; then
    [ -x "$WORK/build-$kind/render_mpi" ] || { echo "FAIL: rbfvol::mpi installed but render_mpi not built"; exit 1; }
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
      OMPI_MCA_btl_vader_single_copy_mechanism=none \
      mpirun -np 2 "$WORK/build-$kind/render_mpi" "$WORK/mpi-$kind.png" > "$WORK/mpi-$kind.log" 2>&1 ||
      { cat "$WORK/mpi-$kind.log"; echo "FAIL: render_mpi on 2 ranks"; exit 1; }
    [ -s "$WORK/mpi-$kind.png" ] || { echo "FAIL: no mpi-$kind.png"; exit 1; }
  fi
  [ -s "$WORK/cloud-$kind.png" ] || { echo "FAIL: no cloud-$kind.png"; exit 1; }
  "$WORK/build-$kind/render_file" "$DATA" "$WORK/file-$kind.exr"
  [ -s "$WORK/file-$kind.exr" ] || { echo "FAIL: no file-$kind.exr"; exit 1; }
  if [ -w /dev/full ]; then # a failed write is an error exit, not "wrote"
    ln -sf /dev/full "$WORK/full.png"
    if "$WORK/build-$kind/render_cloud" "$WORK/full.png" > "$WORK/full.txt" 2>&1; then
      echo "FAIL: render_cloud to /dev/full exited 0"; cat "$WORK/full.txt"; exit 1
    fi
    echo "   (a write to /dev/full fails as it should: $(grep RBF_IMAGE_ERR "$WORK/full.txt"))"
  fi
done

step "pkg-config rbfvol-image, rbfvol-io, shared libraries"
PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig
export PKG_CONFIG_PATH
[ "$(pkg-config --modversion rbfvol)" = "$(sed -n 's/^#define RBFVOL_VERSION_STRING "\(.*\)"/\1/p' "$PREFIX/include/rbfvol_version.h")" ] ||
  { echo "FAIL: pkg-config version differs from rbfvol_version.h"; exit 1; }
pkg-config --exists rbfvol-io || { echo "FAIL: rbfvol-io.pc unusable"; exit 1; }
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror "$EXAMPLES/render_cloud.c" -o "$WORK/render_cloud_pc" \
   $(pkg-config --cflags --libs rbfvol-image)
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror "$EXAMPLES/render_file.c" -o "$WORK/render_file_pc" \
   $(pkg-config --cflags --libs rbfvol-io rbfvol-image)
LD_LIBRARY_PATH=$PREFIX/lib "$WORK/render_cloud_pc" "$WORK/cloud-pc.pfm"
LD_LIBRARY_PATH=$PREFIX/lib "$WORK/render_file_pc" "$DATA" "$WORK/file-pc.png"
echo "ok: examples built and ran against the installed package"
