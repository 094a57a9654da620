#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (-DSTEREOVIEW_SANITIZE=ON)
# in its own build directory and runs the test binary (OpenCL on PoCL included) and the
# sample checks. Fails on any failing test or sanitizer report, leaks included.
#
# Usage: scripts/sanitize.sh [gtest flags...]      e.g. --gtest_filter='Validation*'
# Environment: SANITIZE_BUILD_DIR (default build-asan).
#
# Leaks: scripts/lsan.supp suppresses third-party leaks only (one: OpenImageIO's PNG reader on
# corrupt files, reached by the sample checks). OpenCL on PoCL runs in the test binary and
# reports no leak, so no driver library is suppressed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${SANITIZE_BUILD_DIR:-build-asan}

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
bash scripts/setup.sh "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTEREOVIEW_SANITIZE=ON "${launcher[@]}" \
  -DSTEREOVIEW_BUILD_PERF=OFF -DSTEREOVIEW_BUILD_SAMPLES=ON -DSTEREOVIEW_BUILD_TESTS=ON

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp:print_suppressions=1
export OPENCV_OPENCL_DEVICE=${OPENCV_OPENCL_DEVICE-:CPU:}

log=$build/sanitize.log
status=0
set +e
"$build/bin/opencv_test_stereoview" "$@" >"$log" 2>&1
status=$?
if [ -f "$build/CTestTestfile.cmake" ] && [ $# -eq 0 ]; then
  # The sample checks (bad image files) run the sanitized samples.
  # fast_unwind_on_malloc=0: full allocation stacks through libstdc++ (no frame pointers), so
  # that the OpenImageIO suppression can see its frame.
  (cd "$build" && ASAN_OPTIONS=$ASAN_OPTIONS:fast_unwind_on_malloc=0 ctest --output-on-failure -R 'samples_') \
    >>"$log" 2>&1 || status=1
fi
set -e
tail -n 30 "$log"
if [ $status -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|SUMMARY: (Address|Undefined|Leak)Sanitizer' "$log"; then
  echo "sanitize: FAILED (exit $status); see $log" >&2
  grep -nE 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|SUMMARY: ' "$log" | head -20 >&2 || true
  exit 1
fi
echo "sanitize: OK (tests passed, no sanitizer report; log: $log)"
