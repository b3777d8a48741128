#!/usr/bin/env bash
# Renders every picture of the README and the guide into docs/images/, with the examples
# themselves (headless, deterministic: the same bytes on one adapter and driver).
#
#     bash docs/screenshots.sh
#
# Sizes are small on purpose: the whole folder stays a few hundred kB.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
mkdir -p "$out"
cargo build --release --locked --examples
run() {
    local name=$1
    shift
    echo "== $name $*"
    "target/release/examples/$name" "$@"
}
run showcase --headless --frames 60 --size 640x360 --out "$out/showcase.png"
run showcase --headless --frames 60 --size 256x144 --out "$out/ambient_occlusion_on.png"
run showcase --headless --frames 60 --size 256x144 --no-ambient-occlusion \
    --out "$out/ambient_occlusion_off.png"
run game --headless --frames 300 --size 256x144 --out "$out/game.png"
run cart --headless --frames 10 --size 256x144 --out "$out/cart.png"
run lamps --headless --frames 60 --size 256x144 --out "$out/lamps.png"
run split_screen --headless --frames 60 --size 256x144 --out "$out/split_screen.png"
run gltf_viewer assets/scenes/skinned.gltf --headless --frames 15 --motion-blur --size 256x144 \
    --out "$out/gltf_viewer.png"
run scene_a --variant full --warmup 1 --frames 1 --size 256x144 --out "$out/scene_a.png"
run motion_blur --headless --size 768x144 --out "$out/motion_blur.png"
run auto_exposure --headless --size 960x216 --out "$out/auto_exposure.png"
run taa --headless --size 960x180 --out "$out/taa.png"
run post_gallery --headless --frames 60 --size 640x360 --out "$out/post_gallery.png"
run showcase --headless --inspector --frames 12 --size 640x560 --out "$out/inspector.png"
ls -l "$out"
