#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, idempotent), configures and builds stereoview.
# Usage: scripts/setup.sh [build-dir] [extra cmake args...]   (default build dir: build)
set -euo pipefail
cd "$(dirname "$0")/.."

# Package                 why
#   build-essential cmake   compiler and build system
#   pkg-config              locating OpenImageIO's and OpenCV's flags
#   libopencv-dev           OpenCV 4.6 core/imgproc/calib3d + OpenCVConfig.cmake (the metapackage ships the CMake config)
#   libopencv-contrib-dev   the contrib modules users combine with this one (ximgproc filters)
#   pocl-opencl-icd         OpenCL on this CPU (PoCL), so the UMat/OpenCL path runs and is tested
#   ocl-icd-opencl-dev opencl-headers clinfo   OpenCL ICD loader, headers, and a device check
#   libopenimageio-dev      image I/O of the samples, tests and benchmarks (PNG, PPM/PGM, TIFF, EXR)
#   openimageio-tools       OpenImageIO's CMake config references its tools and fails without them
#   libgtest-dev            GoogleTest for opencv_test_stereoview (Debian ships no opencv_ts)
#   libbenchmark-dev        Google Benchmark for opencv_perf_stereoview
#   python3                 scripts/perf_report.py
PACKAGES=(build-essential cmake pkg-config libopencv-dev libopencv-contrib-dev pocl-opencl-icd
          ocl-icd-opencl-dev opencl-headers clinfo libopenimageio-dev openimageio-tools
          libgtest-dev libbenchmark-dev python3 ${STEREOVIEW_EXTRA_PACKAGES:-})

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

BUILD_DIR=${1:-build}
shift || true
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
