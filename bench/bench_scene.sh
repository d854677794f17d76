#!/usr/bin/env bash
# bench_scene.sh — cloudscene's headless frame rate at 1280x720 (issue 6's figure):
#   1. examples/valley.scene with its 4 clouds;
#   2. the same terrain under 20 clouds (the 4 view sets placed 5 times each);
#   and the floor under them: the valley without clouds, that with a one-quad terrain,
#   and a frame of nothing but sky; both scenes in the thesis look (8-bit, painted sky);
#   both scenes again with the clouds in a layer of half the frame's size (--cloud-layer
#   half), and what that layer changes in the valley's frames (FLIP, below).
# The view sets are baked into a temporary copy of examples/ (cloudgen each NAME.cloud,
# then `cloudrender NAME.render $VIEWS`, VIEWS by default `--views oct:16 --view-size 128`,
# the example's layout; VIEWS='--views 8' for the ring), so the checkout is left as it is.
# valley.scene is one world (SPEC §10: float framebuffer, sky cube map, one tone map).
# Targets (issue 14): >= 100 frames per second with the 4 clouds, >= 60 with 20. Frames go through OSMesa (GALLIUM_DRIVER, default
# llvmpipe: the CPU), --benchmark 120 turning 0.5° a frame.
# Usage: bench/bench_scene.sh BUILD_DIR      (e.g. build; needs cloudgen, cloudrender, cloudscene)
set -u
export LC_ALL=C
build=$(cd "${1:-build}" && pwd) || { echo "bench_scene: no build folder ${1:-build}" >&2; exit 2; }
cloudgen=$build/src/generator/cloudgen
cloudrender=$build/src/renderer/cloudrender
cloudscene=$build/src/scene/cloudscene
src=$(cd "$(dirname "$0")/.." && pwd)
for tool in "$cloudgen" "$cloudrender" "$cloudscene"; do
    [ -x "$tool" ] || { echo "bench_scene: no $tool (build first: cmake --build $build)" >&2; exit 2; }
done
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src"/examples/* "$work/"
names=(cumulus_mediocris cumulus_congestus cumulus_humilis stratocumulus)
for name in "${names[@]}"; do
    data=$(awk '$1 == "cloud" { print $2; exit }' "$work/$name.render")
    (cd "$work" && "$cloudgen" "$name.cloud" -o "$data" && "$cloudrender" --quiet "$name.render" ${VIEWS:---views oct:16 --view-size 128}) ||
        { echo "bench_scene: cannot bake the view set of $name" >&2; exit 1; }
done
# 20 clouds: the terrain, sun, window and observer of valley.scene, then a 5 x 4 grid
grep -v '^[[:space:]]*cloud ' "$work/valley.scene" >"$work/twenty.scene"
k=0
for row in 0 1 2 3 4; do
    for col in 0 1 2 3; do
        name=${names[$(((row + col) % 4))]}
        x=$((200 + col * 350 + (row % 2) * 120)) z=$((250 + row * 260)) y=$((250 + (k % 4) * 50))
        echo "cloud $name-views/$name.views position <$x, $y, $z>" >>"$work/twenty.scene"
        k=$((k + 1))
    done
done
fps() { # fps SCENE [OPTION...] : the frames per second cloudscene reports
    local scene=$1
    shift
    "$cloudscene" "$scene" --headless --size 1280x720 --benchmark 120 "$@" |
        sed -n 's/.*: \([0-9.]*\) frames per second/\1/p'
}
# The floor under the targets: the valley without its clouds, and the same with the
# terrain cut to one quad of the same extent (sky, one quad, read-back and tone map: what
# any frame costs before its terrain and clouds).
grep -v '^[[:space:]]*cloud ' "$work/valley.scene" >"$work/cloudless.scene"
awk '$1 == "terrain" && $2 == "size" && $4 == "spacing" { $5 = ($3 - 1) * $5; $3 = 2 } { print }' \
    "$work/cloudless.scene" >"$work/flat.scene"
# The thesis look of the same scenes and sets (their one-world items left out: 8-bit
# frame, painted sky, fixed-function terrain), and a frame of nothing but sky (looking
# straight up: the clear, the sky box, the read-back and the tone map of one world).
for scene in valley twenty; do
    grep -v '^[[:space:]]*\(sky\|sun colour\|ground albedo\|exposure\)[[:space:]]' "$work/$scene.scene" >"$work/$scene-thesis.scene"
done
valley=$(cd "$work" && fps valley.scene)
twenty=$(cd "$work" && fps twenty.scene)
valley_half=$(cd "$work" && fps valley.scene --cloud-layer half)
twenty_half=$(cd "$work" && fps twenty.scene --cloud-layer half)
cloudless=$(cd "$work" && fps cloudless.scene)
# (a terrain line the awk does not know leaves flat.scene the cloudless one: no figure then)
cmp -s "$work/cloudless.scene" "$work/flat.scene" || flat=$(cd "$work" && fps flat.scene)
sky_only=$(cd "$work" && fps cloudless.scene --camera 700,20,90,10,89)
valley_thesis=$(cd "$work" && fps valley-thesis.scene)
twenty_thesis=$(cd "$work" && fps twenty-thesis.scene)
echo "cloudscene --headless 1280x720 (GALLIUM_DRIVER=$GALLIUM_DRIVER, $(nproc) CPUs):"
echo "  valley.scene, 4 clouds:  ${valley:-?} frames per second"
echo "  20 clouds:               ${twenty:-?} frames per second"
echo "  the clouds in a layer of half the size (--cloud-layer half): ${valley_half:-?} and"
echo "  ${twenty_half:-?} frames per second"
echo "  targets:                 >= 100 (4 clouds) and >= 60 (20 clouds) frames per second"
echo "  floor: no clouds ${cloudless:-?}, no clouds and a one-quad terrain ${flat:-?}, nothing but"
echo "  sky ${sky_only:-?} frames per second"
echo "  the thesis look (8-bit frame, painted sky) of the same scenes and sets: ${valley_thesis:-?} (4 clouds)"
echo "  and ${twenty_thesis:-?} (20 clouds) frames per second"
# What the half layer changes: the valley's frames from the five viewpoints of
# validate_scene.sh at 1280x720, half against full, FLIP over the frame and over the
# clouds' pixels (where the full frame differs from the cloudless one by more than 2
# codes). Two path-traced frames of one world differ by 0.013-0.018. Needs the reference
# Python (../shared/tools/setup_reference.sh); without it, skipped.
tools=$src/../shared/tools
[ -d "$tools" ] || tools=/work/shared/tools
if py=$("$tools/setup_reference.sh" 2>/dev/null) && [ -x "$py" ]; then
    echo "  the half layer against the full one at 1280x720 (FLIP, frame / clouds' pixels):"
    for entry in "observer|700,20,90,10,12" "horizon|300,300,25,45,3" "below|520,620,20,0,80" \
        "above|520,380,700,0,-55" "beside|1150,600,450,0,2"; do
        name=${entry%%|*} camera=${entry#*|}
        for where in full half; do
            (cd "$work" && "$cloudscene" valley.scene --headless --size 1280x720 --camera "$camera" \
                --cloud-layer "$where" -o "$work/$name-$where.png") >/dev/null 2>&1
        done
        (cd "$work" && "$cloudscene" cloudless.scene --headless --size 1280x720 --camera "$camera" \
            -o "$work/$name-bare.png") >/dev/null 2>&1
        "$py" - "$work/$name-full.png" "$work/$name-bare.png" "$work/$name-mask.npz" <<'PY'
import sys, numpy as np
from PIL import Image
full, bare = (np.asarray(Image.open(p).convert("RGB")).astype(int) for p in sys.argv[1:3])
np.savez(sys.argv[3], cloud_depth=(np.abs(full - bare).max(axis=2) > 2).astype(float))
PY
        r=$("$py" "$tools/framecmp.py" "$work/$name-half.png" "$work/$name-full.png" --clouds "$work/$name-mask.npz")
        echo "    $name: $(echo "$r" | awk '{ for (i = 1; i < NF; i++) if ($i == "flip" || $i == "flip_clouds") printf "%s ", $(i + 1) }')"
    done
fi
[ -n "$valley" ] && [ -n "$twenty" ] || exit 1
awk -v a="$valley" -v b="$twenty" 'BEGIN { exit !(a >= 100 && b >= 60) }' || { echo "below the target"; exit 1; }
