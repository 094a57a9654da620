#!/usr/bin/env bash
# Set up, build, and run the whole test suite (CTest: opencv_test_stereoview incl. the OpenCL
# tests on PoCL, the installed-package consumer test, the sample checks). Fails when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
# OpenCV ignores CPU OpenCL devices unless asked: select PoCL so the UMat path really runs.
export OPENCV_OPENCL_DEVICE=${OPENCV_OPENCL_DEVICE-:CPU:}
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
