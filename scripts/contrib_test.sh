#!/usr/bin/env bash
# Runs the in-tree test sets of the build scripts/contrib_build.sh made:
#   1. opencv_test_stereoview (opencv_ts; OpenCL on PoCL with OPENCV_OPENCL_DEVICE=:CPU:), then
#      its CPU tests again on the lower dispatched variants (OPENCV_CPU_DISABLE: AVX2, baseline),
#      as test/CMakeLists.txt does standalone,
#   2. a perf smoke of opencv_perf_stereoview (OpenCV's perf framework, one sample per case),
#   3. test/python/test_stereoview.py against the cv2 of that build.
# Fails when any fails. Python: /usr/bin/python3, the interpreter contrib_build.sh builds cv2 for.
#
# Usage: scripts/contrib_test.sh [gtest flags for the accuracy tests...]
# Environment: CONTRIB_BUILD_DIR (default build-contrib), CONTRIB_PERF_FILTER (gtest filter of
#   the perf smoke, default the Teddy cases of every benchmark).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${CONTRIB_BUILD_DIR:-$root/build-contrib}
case $build in /*) ;; *) build=$root/$build ;; esac
export OPENCV_OPENCL_DEVICE=${OPENCV_OPENCL_DEVICE-:CPU:}
bin=$build/bin
status=0

echo "== contrib: opencv_test_stereoview"
if ! "$bin/opencv_test_stereoview" "$@"; then
  echo "contrib_test: opencv_test_stereoview FAILED" >&2; status=1
fi

# The CPU tests on the lower variants of the dispatched files (OpenCV's CPU_DISPATCH of
# contrib_build.sh: AVX2 and AVX512_SKX over an SSE4.2 baseline); the filter as test/CMakeLists.txt.
for disable in AVX512-SKX AVX512-SKX,AVX2; do
  echo "== contrib: opencv_test_stereoview, CPU tests with OPENCV_CPU_DISABLE=$disable"
  if ! OPENCV_CPU_DISABLE=$disable "$bin/opencv_test_stereoview" --gtest_filter='-OCL*:*OCL_*:Validation_UMat*:Scenes/*'; then
    echo "contrib_test: opencv_test_stereoview (OPENCV_CPU_DISABLE=$disable) FAILED" >&2; status=1
  fi
done

echo "== contrib: opencv_perf_stereoview (smoke)"
filter=${CONTRIB_PERF_FILTER:-*teddy*}
if ! "$bin/opencv_perf_stereoview" --perf_min_samples=1 --perf_force_samples=1 \
     --gtest_filter="$filter" --gtest_output="xml:$build/perf_smoke.xml"; then
  echo "contrib_test: opencv_perf_stereoview FAILED" >&2; status=1
fi

echo "== contrib: test/python/test_stereoview.py"
pydir=$(ls -d "$build"/lib/python3* 2>/dev/null | head -n 1 || true)
if [ -z "$pydir" ] || ! PYTHONPATH="$pydir${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 test/python/test_stereoview.py -v; then
  echo "contrib_test: test/python/test_stereoview.py FAILED (cv2 from '$pydir')" >&2; status=1
fi
exit $status
