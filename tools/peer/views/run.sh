#!/usr/bin/env bash
# Batch throughput against three-vrm: Godette at 768x768, VIEWS orbit views (8), colour + normal +
# depth per view. sumi: `sumi batch` (one process: device, load, renders, EXR files with the
# normal and depth layers, sidecars, manifest). three-vrm: three renders and three full
# readbacks per view in headless Chromium on lavapipe (tools/peer/views/views.js).
# Run from the project root after `cargo build --release` and the peer's first run
# (`bash ../shared/peer/run.sh --shots=godette:full --backends=vulkan --frames=1 --warm=0`).
# Usage: bash tools/peer/views/run.sh [runs] [views]   (SUMI_BIN: another sumi binary to time)
# sumi's second figure is the rate once started: (3 x views - views) / (t(3 x views) - t(views)).
set -euo pipefail
RUNS=${1:-3}
VIEWS=${2:-8}
WORK=${PEER_WORK:-target/peer}
BIN=${SUMI_BIN:-target/release/sumi}
[ -f "$WORK/node_modules/@pixiv/three-vrm/package.json" ] || {
  echo "run the peer once first: bash ../shared/peer/run.sh --shots=godette:full --backends=vulkan --frames=1 --warm=0" >&2
  exit 1
}
cp tools/peer/views/views.html tools/peer/views/views.js "$WORK/web/"
cp ../shared/assets/vrm0/Godette_vrm_v4.vrm "$WORK/assets/"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/job.toml" <<JOB
version = 1
output = "out"
size = [768, 768]
layers = ["normal", "depth"]
[[models]]
path = "$(pwd)/../shared/assets/vrm0/Godette_vrm_v4.vrm"
[[views]]
orbit = { count = $VIEWS, elevation = 15.0, fov = 30.0 }
JOB
# The same job with three times the views: the difference of the two runs is the rate once
# the device, pipelines and model are up (three-vrm's figure excludes its browser start too).
sed "s/count = $VIEWS,/count = $((3 * VIEWS)),/" "$tmp/job.toml" > "$tmp/job3.toml"
seconds() {
  rm -rf "$tmp/out"
  local start end
  start=$(date +%s.%N)
  SUMI_VALIDATION=0 "$BIN" batch "$1" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$end - $start" | bc
}
for r in $(seq "$RUNS"); do
  one=$(seconds "$tmp/job.toml")
  three=$(seconds "$tmp/job3.toml")
  awk -v r="$r" -v n="$VIEWS" -v a="$one" -v b="$three" \
    'BEGIN { printf "sumi run %s: %.2f views/s (whole process, %.2f s); %.2f views/s once started (%d more views in %.2f s more)\n", r, n / a, a, 2 * n / (b - a), 2 * n, b - a }'
  echo "three-vrm run $r, no AA: $(node tools/peer/views/run.mjs 768 "$VIEWS" 3 0)"
  echo "three-vrm run $r, MSAA 4x: $(node tools/peer/views/run.mjs 768 "$VIEWS" 3 1)"
done
