#!/usr/bin/env bash
# The main job on bundled data: set up, build, and synthesize the centre view of Teddy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
./build/bin/stereoview_synthesize "$@"
