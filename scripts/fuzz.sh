#!/usr/bin/env bash
# Builds the libFuzzer target test/fuzz/fuzz_synthesize with clang, ASan and UBSan (library
# included) and runs it for a bounded time on the seed corpus test/fuzz/corpus/.
# Fails on a crash, a timeout, a sanitizer report or a leak.
#
# Usage: scripts/fuzz.sh [seconds (default 60)] [extra libFuzzer flags...]
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_WORK_DIR (default $FUZZ_BUILD_DIR/fuzz-run).
# Findings are written to $FUZZ_WORK_DIR/artifacts/; replay one with
#   $FUZZ_BUILD_DIR/bin/fuzz_synthesize <file>
# and add it as a regression test in test/test_validation.cpp or test/test_extremes.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
shift || true
build=${FUZZ_BUILD_DIR:-build-fuzz}
work=${FUZZ_WORK_DIR:-$build/fuzz-run}

# clang and libFuzzer (Debian: clang + libclang-rt-14-dev, which ships libclang_rt.fuzzer),
# installed by the project's setup script when missing; it also configures and builds.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ STEREOVIEW_EXTRA_PACKAGES="clang libclang-rt-14-dev ${STEREOVIEW_EXTRA_PACKAGES:-}" \
  bash scripts/setup.sh "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" -DSTEREOVIEW_BUILD_FUZZERS=ON -DSTEREOVIEW_SANITIZE=ON \
    -DSTEREOVIEW_BUILD_TESTS=OFF -DSTEREOVIEW_BUILD_SAMPLES=OFF -DSTEREOVIEW_BUILD_PERF=OFF
fuzzer=$build/bin/fuzz_synthesize
[ -x "$fuzzer" ] || { echo "fuzz: $fuzzer was not built" >&2; exit 1; }

# The seed corpus stays read-only: new inputs go to a scratch corpus that is merged into it.
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
log=$work/fuzz.log
set +e
"$fuzzer" "$work/corpus" "$root/test/fuzz/corpus" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
  -max_len=8192 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$@" >"$log" 2>&1
rc=$?
set -e
tail -n 25 "$log"
if [ $rc -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$log"; then
  echo "fuzz: FAILED (exit $rc); findings in $work/artifacts/:" >&2
  ls -l "$work/artifacts" >&2 || true
  exit 1
fi
echo "fuzz: OK, $(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?') executions in ${seconds}s, no findings"
