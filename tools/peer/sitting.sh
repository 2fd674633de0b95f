#!/usr/bin/env bash
# One sitting against three-vrm: the peer (Godette and the demo bust, both backends, 1080p)
# three times, and between its runs two sumi binaries alternated, three pairs each time:
# the demo (`--shadows --frames 10`), Godette in the peer's framing (`--fov 30 --fit box
# --frames 20`) and the core demo graph (the floor), wall ms (median of each run's frames).
# Usage, from the project root after `cargo build --release`:
#   bash tools/peer/sitting.sh BEFORE_BIN AFTER_BIN
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: bash tools/peer/sitting.sh BEFORE_BIN AFTER_BIN" >&2; exit 2; }
BINS=("$1" "$2")
G=../shared/assets/vrm0/Godette_vrm_v4.vrm
LOGS=$(mktemp -d)
trap 'rm -rf "$LOGS"' EXIT
wall() { "$@" 2>&1 | grep -E '^wall: (demo )?frame' | awk '{print $(NF-2)}'; }
peer() {
  bash ../shared/peer/run.sh --shots=godette:full,demo:full --backends=vulkan,angle-gl-egl \
    --li=pi > "$LOGS/peer_$1.log" 2>&1
  grep -E '^(vulkan|angle-gl-egl) +\| (godette|demo):full +\| (lava|llvm)' "$LOGS/peer_$1.log" |
    awk -F'|' -v r="$1" '{print "peer " r ":", $1, $2, $5}'
}
sumi() {
  for pair in 1 2 3; do
    for bin in "${BINS[@]}"; do
      demo=$(wall "$bin" bench --model assets/demo.glb --shadows --frames 10)
      godette=$(wall "$bin" bench --model "$G" --fov 30 --fit box --frames 20)
      floor=$(wall "$bin" bench --frames 10)
      echo "sumi $1.$pair $bin: demo $demo godette $godette floor $floor"
    done
  done
}
date
peer a
sumi a
peer b
sumi b
peer c
date
