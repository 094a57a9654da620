#!/usr/bin/env bash
# stereoview_synthesize --device opencl on the bundled Teddy pair: the OpenCL chain runs
# (the sample names the OpenCL device), and the view's NRMSE matches the CPU run's within
# 0.01 (measured: identical to four decimals for sq and tr inverse). Also --device with a
# bad value is a usage error (exit 2).
# Usage: sample_device.sh <stereoview_synthesize>
set -u
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
nrmse() { sed -n 's/^quality .*NRMSE all \([0-9.]*\).*/\1/p' "$1"; }
for agg in sq tr; do
  "$bin" --aggregator "$agg" --device cpu --out "$work/cpu.png" >"$work/cpu.txt" 2>&1 || { echo "FAIL: cpu run ($agg)"; cat "$work/cpu.txt"; fail=1; continue; }
  OPENCV_OPENCL_DEVICE=${OPENCV_OPENCL_DEVICE:-:CPU:} "$bin" --aggregator "$agg" --device opencl --out "$work/ocl.png" >"$work/ocl.txt" 2>&1 \
    || { echo "FAIL: opencl run ($agg)"; cat "$work/ocl.txt"; fail=1; continue; }
  grep -q '^device     OpenCL: ' "$work/ocl.txt" || { echo "FAIL: no OpenCL device line ($agg)"; cat "$work/ocl.txt"; fail=1; }
  a=$(nrmse "$work/cpu.txt"); b=$(nrmse "$work/ocl.txt")
  if [ -z "$a" ] || [ -z "$b" ]; then echo "FAIL: no NRMSE ($agg)"; fail=1; continue; fi
  if awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.01) }'; then
    echo "ok: $agg NRMSE cpu $a, opencl $b"
  else
    echo "FAIL: $agg NRMSE cpu $a, opencl $b"; fail=1
  fi
  [ -s "$work/ocl.png" ] || { echo "FAIL: no view written ($agg)"; fail=1; }
done
"$bin" --device gpu >"$work/bad.txt" 2>&1
rc=$?
if [ "$rc" -eq 2 ]; then echo "ok: --device gpu is a usage error"; else echo "FAIL: --device gpu gave exit $rc"; cat "$work/bad.txt"; fail=1; fi
exit $fail
