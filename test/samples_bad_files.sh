#!/usr/bin/env bash
# The samples must reject zero-byte, truncated and corrupt image files and unreadable paths
# with a clear message (naming the file) and a non-zero exit status, never crash, and never
# leave an output file behind. Registered in CTest (test/CMakeLists.txt) as samples_bad_files.
#
# Usage: samples_bad_files.sh STEREOVIEW_SYNTHESIZE [STEREOVIEW_DISPARITY]
set -u
synth=${1:?usage: samples_bad_files.sh STEREOVIEW_SYNTHESIZE [STEREOVIEW_DISPARITY]}
disp=${2:-}
abspath() { (cd "$(dirname "$1")" && echo "$(pwd)/$(basename "$1")"); }
synth=$(abspath "$synth")
[ -x "$synth" ] || { echo "not an executable: $synth"; exit 1; }
if [ -n "$disp" ]; then
  disp=$(abspath "$disp")
  [ -x "$disp" ] || { echo "not an executable: $disp"; exit 1; }
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

# Test images, written with Python's zlib (no image tool needed): a valid 64x48 RGB PNG pair,
# then damaged copies.
python3 - <<'EOF' || { echo "cannot write the test images (python3)"; exit 1; }
import random, struct, zlib
def png(path, w, h, seed, shift=0):
    rnd = random.Random(seed)
    base = [rnd.randrange(256) for _ in range(w * 3 + 64)]
    raw = b"".join(b"\0" + bytes(base[(x + shift) * 3 % len(base) + c] for x in range(w) for c in range(3))
                   for y in range(h))
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    open(path, "wb").write(data)
    return data
left = png("left.png", 64, 48, 1)
png("right.png", 64, 48, 1, shift=3)
open("empty.png", "wb").close()
open("truncated.png", "wb").write(left[: len(left) // 2])          # cut inside IDAT
open("header_only.png", "wb").write(left[:33])                     # signature + IHDR, no data
bad = bytearray(left); bad[60:90] = bytes(30)                       # zeroed IDAT bytes: CRC/zlib error
open("corrupt.png", "wb").write(bytes(bad))
open("garbage.png", "wb").write(bytes(random.Random(7).randrange(256) for _ in range(4096)))
open("text.ppm", "wb").write(b"this is not an image\n")
open("short.ppm", "wb").write(b"P6\n64 48\n255\n" + bytes(100))   # header promises 9216 bytes
EOF
mkdir adir

fail=0
n=0
# expect_failure NAME FILE-TO-MENTION COMMAND...: non-zero exit below 128 (no signal), a
# message on stderr naming the file, and no output file.
expect_failure() {
  local name=$1 mention=$2
  shift 2
  n=$((n + 1))
  rm -f out.png out.exr
  "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  if [ $rc -eq 0 ]; then
    echo "FAIL [$name]: exit status 0 (expected an error)"; fail=1
  elif [ $rc -ge 128 ]; then
    echo "FAIL [$name]: killed by signal $((rc - 128)) (crash)"; fail=1
  elif ! grep -qF -- "$mention" stderr.txt; then
    echo "FAIL [$name]: exit $rc but stderr does not name '$mention':"; sed 's/^/    /' stderr.txt | head -5; fail=1
  elif [ -e out.png ] || [ -e out.exr ]; then
    echo "FAIL [$name]: exit $rc but an output file was written"; fail=1
  else
    echo "ok   [$name]: exit $rc: $(head -c 200 stderr.txt | tr '\n' ' ')"
  fi
}

# Sanity: the valid pair works (otherwise every failure below would prove nothing).
n=$((n + 1))
if "$synth" --left left.png --right right.png --aggregator sq --num-disparities 8 --out ok.png >/dev/null 2>stderr.txt \
   && [ -s ok.png ]; then
  echo "ok   [valid pair]: synthesized ok.png"
else
  echo "FAIL [valid pair]: $(head -c 300 stderr.txt)"; fail=1
fi

run_synth() { "$synth" --aggregator sq --num-disparities 8 --out out.png "$@"; }
for f in empty.png truncated.png header_only.png corrupt.png garbage.png text.ppm short.ppm; do
  expect_failure "synthesize: left $f" "$f" run_synth --left "$f" --right right.png
  expect_failure "synthesize: right $f" "$f" run_synth --left left.png --right "$f"
done
expect_failure "synthesize: missing file" "missing.png" run_synth --left missing.png --right right.png
expect_failure "synthesize: directory" "adir" run_synth --left left.png --right adir
expect_failure "synthesize: missing --data dir" "no_such_dir" "$synth" --data no_such_dir --out out.png
expect_failure "synthesize: bad --truth" "corrupt.png" run_synth --left left.png --right right.png --truth corrupt.png
if [ "$(id -u)" -ne 0 ]; then # root reads any file
  cp left.png locked.png && chmod 000 locked.png
  expect_failure "synthesize: unreadable file" "locked.png" run_synth --left locked.png --right right.png
fi
expect_failure "synthesize: unwritable output" "no_such_dir/out.png" \
  "$synth" --left left.png --right right.png --aggregator sq --num-disparities 8 --out no_such_dir/out.png

if [ -n "$disp" ]; then
  run_disp() { "$disp" --aggregator sq --num-disparities 8 --out out.png "$@"; }
  for f in empty.png truncated.png corrupt.png garbage.png short.ppm; do
    expect_failure "disparity: left $f" "$f" run_disp --left "$f" --right right.png
    expect_failure "disparity: right $f" "$f" run_disp --left left.png --right "$f"
  done
  expect_failure "disparity: missing file" "missing.png" run_disp --left left.png --right missing.png
  expect_failure "disparity: directory" "adir" run_disp --left adir --right right.png
fi

echo "$n checks"
exit $fail
