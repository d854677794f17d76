#!/usr/bin/env bash
# golden.scene — golden frames of cloudscene through OSMesa (headless), 320x180, in the
# fixture world of make_fixture.sh (the blob at <256, 220, 256>, its shadow near
# <366, ~0, 366>):
#   beside   the blob seen from 100 units on its −z side at its height (view 0 alone)
#   under    straight under the blob, looking up (the view from below alone)
#   shadow   from 600 above the ground at pitch −89, the blob and its shadow both in the frame
# and of one world (SPEC §10; one_sky.scene and one_cloud.scene, a Preetham sky):
#   world_sky      the sky alone, looking up away from the sun
#   world_terrain  the terrain under sun and sky from 300 above it, looking down at 40°
#   world_cloud    the blob baked under that sky (method full), seen beside it over the sky
#   world_cloud_half  the same with the clouds in a layer of half the frame's size
#                  (--cloud-layer half), composited over sky and terrain
#
# Compared on the 8-bit bytes with png_diff (not cloudcompare, which reads a PNG back as
# linear radiance through the inverse tone curve and so magnifies differences in bright
# pixels). Tolerance: max 3/255 on any channel of any pixel and a mean of 0.05/255 over the
# frame. llvmpipe is deterministic (the same bytes for any LP_NUM_THREADS), so on one
# machine the difference is 0; the bound leaves room for other Mesa versions' rounding of
# texture filtering and blending (a step of 1–2 codes on edges), while a changed weight, a
# misplaced quad or shadow, or another tone moves many pixels by far more.
#
# On a failure the frame is kept in ./scene-golden-failures/ and its path printed.
# --update rewrites tests/scene/golden/NAME.png (`cmake --build B --target scene-golden-update`).
#
# Usage: run_scene_golden.sh [--update] CLOUDSCENE PNG_DIFF WORLD_DIR SOURCE_DIR
set -u
export LC_ALL=C
update=0
if [ "${1:-}" = "--update" ]; then
    update=1
    shift
fi
if [ $# -ne 4 ]; then
    echo "Usage: run_scene_golden.sh [--update] CLOUDSCENE PNG_DIFF WORLD_DIR SOURCE_DIR" >&2
    exit 2
fi
cloudscene=$1
png_diff=$2
world=$3
golden_dir=$4/tests/scene/golden
max_abs=3
max_mean=0.05
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

names=(beside under shadow world_sky world_terrain world_cloud world_cloud_half)
camera_of() {
    case $1 in
        beside) echo 256,156,220,0,0 ;;
        under) echo 256,256,60,0,89 ;;
        shadow) echo 330,330,600,0,-89 ;;
        world_sky) echo 256,256,20,60,35 ;;
        world_terrain) echo 100,100,300,45,-40 ;;
        world_cloud | world_cloud_half) echo 256,156,220,0,5 ;;
    esac
}
options_of() {
    case $1 in
        world_cloud_half) echo --cloud-layer half ;;
        *) echo --cloud-layer full ;;
    esac
}
scene_of() {
    case $1 in
        world_sky | world_terrain) echo one_sky.scene ;;
        world_cloud | world_cloud_half) echo one_cloud.scene ;;
        *) echo world.scene ;;
    esac
}
mkdir -p "$golden_dir" 2>/dev/null
for name in "${names[@]}"; do
    frame=$work/$name.png
    if ! "$cloudscene" "$world/$(scene_of "$name")" --headless --size 320x180 --camera "$(camera_of "$name")" \
        $(options_of "$name") -o "$frame" 2>"$work/$name.err"; then
        fail "$name: cloudscene failed: $(head -c 500 "$work/$name.err")"
        continue
    fi
    if [ "$update" -eq 1 ]; then
        cp "$frame" "$golden_dir/$name.png" && echo "updated $golden_dir/$name.png ($(wc -c <"$frame") bytes)" ||
            fail "$name: cannot write $golden_dir/$name.png"
        continue
    fi
    golden=$golden_dir/$name.png
    if [ ! -f "$golden" ]; then
        fail "$name: no golden frame $golden (make it with: run_scene_golden.sh --update ...)"
        continue
    fi
    if result=$("$png_diff" --max "$max_abs" --mean "$max_mean" "$frame" "$golden" 2>&1); then
        echo "golden.scene.$name: within tolerance ($result, bounds max $max_abs mean $max_mean)"
        rm -f "scene-golden-failures/$name.png"
        rmdir scene-golden-failures 2>/dev/null
    else
        mkdir -p scene-golden-failures
        cp "$frame" "scene-golden-failures/$name.png"
        fail "$name: differs from $golden: $result (bounds max $max_abs mean $max_mean); frame: $PWD/scene-golden-failures/$name.png"
    fi
done
if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
