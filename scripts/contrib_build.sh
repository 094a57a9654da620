#!/usr/bin/env bash
# Builds this module inside OpenCV's own tree, the opencv_contrib way: Debian's source package
# of OpenCV 4.6 (fetched once into a cache outside the clone), -DOPENCV_EXTRA_MODULES_PATH at a
# folder holding a link named stereoview to this clone, a minimal BUILD_LIST with Python 3 on.
# Builds opencv_stereoview, opencv_test_stereoview, opencv_perf_stereoview and cv2.
#
# Usage: scripts/contrib_build.sh [extra cmake -D options...]
# Environment:
#   STEREOVIEW_CACHE      cache of the OpenCV source and of ccache (default /var/cache/stereoview);
#                         a second run reuses it, delete it for a cold build
#   CONTRIB_BUILD_DIR     OpenCV build folder (default build-contrib in the clone)
#   CONTRIB_JOBS          parallel jobs (default 2); the build runs under nice -n 15
# Afterwards: $CONTRIB_BUILD_DIR/bin/opencv_{test,perf}_stereoview, cv2 under
# $CONTRIB_BUILD_DIR/lib/python3 (see scripts/contrib_test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
cache=${STEREOVIEW_CACHE:-/var/cache/stereoview}
build=${CONTRIB_BUILD_DIR:-$root/build-contrib}
case $build in /*) ;; *) build=$root/$build ;; esac
jobs=${CONTRIB_JOBS:-2}
start=$(date +%s)
stamp() { echo "contrib_build: $* ($(( $(date +%s) - start )) s)"; }

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

# --- 1. build dependencies --------------------------------------------------------------------
# dpkg-dev: apt-get source unpacks with dpkg-source. Image codecs from the system, so that no
# 3rdparty library is built from source.
packages=(dpkg-dev python3-dev python3-numpy ccache libpng-dev libjpeg-dev zlib1g-dev
          ocl-icd-opencl-dev opencl-headers pocl-opencl-icd)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

# --- 2. the OpenCV source, once ---------------------------------------------------------------
src_list=/etc/apt/sources.list.d/stereoview-deb-src.sources
need_update=0
if [ ! -f "$src_list" ]; then
  # The configured deb entries, as deb-src, in a file of their own.
  sed 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | as_root tee "$src_list" >/dev/null
  need_update=1
fi
opencv_src=$(ls -d "$cache"/src/opencv-4.6.0*/ 2>/dev/null | head -n 1 || true)
if [ -z "$opencv_src" ] || [ ${#missing[@]} -gt 0 ]; then
  if [ $need_update = 1 ] || ! apt-cache showsrc opencv >/dev/null 2>&1; then as_root apt-get update -qq; fi
fi
if [ ${#missing[@]} -gt 0 ]; then
  stamp "installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if [ -z "$opencv_src" ]; then
  stamp "fetching Debian's OpenCV source into $cache/src"
  as_root mkdir -p "$cache/src"
  (cd "$cache/src" && as_root apt-get source -qq opencv >/dev/null)
  opencv_src=$(ls -d "$cache"/src/opencv-4.6.0*/ | head -n 1)
fi
opencv_src=${opencv_src%/}
[ -f "$opencv_src/CMakeLists.txt" ] || { echo "contrib_build: no OpenCV tree in $opencv_src" >&2; exit 1; }
stamp "OpenCV source: $opencv_src"

# --- 3. configure -----------------------------------------------------------------------------
# The extra-modules folder holds only a link named stereoview to this clone.
mkdir -p "$build/extra_modules"
ln -sfn "$root" "$build/extra_modules/stereoview"

launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_DIR=${CCACHE_DIR:-$cache/ccache}
  as_root mkdir -p "$CCACHE_DIR"
  launcher=(-DENABLE_CCACHE=ON)
else
  launcher=(-DENABLE_CCACHE=OFF)
fi

# Nothing can be downloaded here: every option that would fetch a 3rdparty package is off
# (IPP, ADE, protobuf, ...); the configure log is checked for download attempts below.
# CPU: OpenCV's dispatch, as the standalone build (issue 14): an SSE4.2 baseline and AVX2 and
# AVX-512 (SKX) variants of every dispatched file (ocv_add_dispatched_file in CMakeLists.txt),
# chosen at run time; the module's dispatched files are listed there.
cmake -S "$opencv_src" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release \
  -DOPENCV_EXTRA_MODULES_PATH="$build/extra_modules" \
  -DBUILD_LIST=core,imgproc,imgcodecs,calib3d,features2d,flann,stereoview,python3,ts \
  -DBUILD_opencv_python3=ON -DBUILD_opencv_python2=OFF -DPYTHON3_EXECUTABLE=/usr/bin/python3 \
  -DBUILD_TESTS=ON -DBUILD_PERF_TESTS=ON -DBUILD_opencv_apps=OFF -DBUILD_EXAMPLES=OFF \
  -DBUILD_DOCS=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_java=OFF -DBUILD_opencv_js=OFF \
  -DBUILD_opencv_world=OFF -DINSTALL_TESTS=OFF -DINSTALL_C_EXAMPLES=OFF -DINSTALL_PYTHON_EXAMPLES=OFF \
  -DOPENCV_DOWNLOAD_TRIES=0 -DOPENCV_DOWNLOAD_TRIES_LIST= -DOPENCV_SKIP_PYTHON_LOADER=OFF \
  -DENABLE_PRECOMPILED_HEADERS=OFF -DOPENCL_INCLUDE_DIR:PATH=/usr/include/CL/ \
  -DWITH_IPP=OFF -DWITH_ADE=OFF -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF -DWITH_OPENEXR=OFF \
  -DWITH_TIFF=OFF -DWITH_WEBP=OFF -DWITH_PROTOBUF=OFF -DWITH_QUIRC=OFF -DWITH_LAPACK=OFF \
  -DWITH_EIGEN=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_GTK=OFF \
  -DWITH_QT=OFF -DWITH_VTK=OFF -DWITH_1394=OFF -DWITH_ITT=OFF -DWITH_CAROTENE=OFF \
  -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF -DWITH_IMGCODEC_PXM=ON -DWITH_IMGCODEC_PFM=OFF \
  -DWITH_OPENCL=ON -DWITH_VA=OFF -DWITH_VA_INTEL=OFF -DWITH_CUDA=OFF -DWITH_TBB=OFF -DWITH_OPENMP=OFF \
  -DBUILD_ZLIB=OFF -DBUILD_PNG=OFF -DBUILD_JPEG=OFF -DBUILD_TIFF=OFF -DBUILD_WEBP=OFF \
  -DCPU_BASELINE=SSE4_2 "-DCPU_DISPATCH=AVX2;AVX512_SKX" \
  -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O3 -DNDEBUG" \
  "${launcher[@]}" "$@" 2>&1 | tee "$build/configure.log" | tail -n 5
[ "${PIPESTATUS[0]}" = 0 ] || { echo "contrib_build: configure failed, see $build/configure.log" >&2; exit 1; }
# OpenCV logs every download it tries to CMakeDownloadLog.txt ("#try" lines).
if grep -iE 'downloading|download failed|FAILED to download' "$build/configure.log" ||
   grep -s '^#try' "$build/CMakeDownloadLog.txt"; then
  echo "contrib_build: the configure step tried to download something (above)" >&2; exit 1
fi
grep -qE 'To be built:.*stereoview' "$build/configure.log" || { echo "contrib_build: stereoview is not among the modules to build" >&2; exit 1; }
stamp "configured"

# --- 4. build ---------------------------------------------------------------------------------
targets=${CONTRIB_TARGETS:-opencv_stereoview opencv_test_stereoview opencv_perf_stereoview opencv_python3}
# shellcheck disable=SC2086
nice -n 15 cmake --build "$build" -j "$jobs" --target $targets
stamp "built"
