#!/usr/bin/env bash
# Batch throughput against three-vrm: Godette at 768x768, VIEWS orbit views (8), colour + normal +
# depth per view. sumi: `sumi batch` (one process: device, load, renders, EXR files with the
# normal and depth layers, sidecars, manifest). three-vrm: three renders and three full
# readbacks per view in headless Chromium on lavapipe (tools/peer/views/views.js).
# Run from the project root after `cargo build --release` and the peer's first run
# (`bash ../shared/peer/run.sh --shots=godette:full --backends=vulkan --frames=1 --warm=0`).
# Usage: bash tools/peer/views/run.sh [runs] [views]
set -euo pipefail
RUNS=${1:-3}
VIEWS=${2:-8}
WORK=${PEER_WORK:-target/peer}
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
for r in $(seq "$RUNS"); do
  rm -rf "$tmp/out"
  start=$(date +%s.%N)
  SUMI_VALIDATION=0 target/release/sumi batch "$tmp/job.toml" 2>/dev/null
  end=$(date +%s.%N)
  awk -v r="$r" -v n="$VIEWS" -v s="$start" -v e="$end" \
    'BEGIN { printf "sumi run %s: %.2f views/s (whole process, %.2f s)\n", r, n / (e - s), e - s }'
  echo "three-vrm run $r, no AA: $(node tools/peer/views/run.mjs 768 "$VIEWS" 3 0)"
  echo "three-vrm run $r, MSAA 4x: $(node tools/peer/views/run.mjs 768 "$VIEWS" 3 1)"
done
