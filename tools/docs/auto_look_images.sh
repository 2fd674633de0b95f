#!/usr/bin/env bash
# Renders the images of docs/auto-look.md: Godette (VRM 0.x), the VRM 1.0 MToon test file and
# the demo bust, each with its authored look and with `--look auto`, under a single light at
# three angles. Needs ../shared/assets beside the checkout (the images carry the credits of
# ../shared/assets/LICENSES.md, repeated in docs/auto-look.md).
# Usage: bash tools/docs/auto_look_images.sh   (from the project root; release build)
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
out=docs/images/auto_look
mkdir -p "$out"
export SUMI_CACHE_DIR
SUMI_CACHE_DIR=$(mktemp -d)
trap 'rm -rf "$SUMI_CACHE_DIR"' EXIT
assets=../shared/assets
render() { # name model framing...
  local name=$1 model=$2
  shift 2
  for yaw in 40 -45 -100; do
    ./target/release/sumi render "$model" "$@" --lights single --light-yaw "$yaw" \
      --size 320x320 -o "$out/${name}_authored_${yaw}.png" 2>/dev/null
    ./target/release/sumi render "$model" "$@" --look auto --lights single --light-yaw "$yaw" \
      --size 320x320 -o "$out/${name}_auto_${yaw}.png" 2>/dev/null
  done
}
render godette "$assets/vrm0/Godette_vrm_v4.vrm" --portrait
render vrm1_mtoon_uv "$assets/vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm"
render demo assets/demo.glb --portrait
ls "$out"
