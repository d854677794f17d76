#!/usr/bin/env bash
# cli.scene_octahedral — an octahedral set (issue 16) in the fly-through, headless: walking
# the viewer round the blob along great circles in 2° steps — the horizontal one, and a
# vertical one from 60° below to 75° above — always looking at its centre, the cloud's
# pixels change by at most 12/255 per step, mean 0.8/255, round it in the thesis look; by
# at most 24/255, mean 0.5/255 (the sRGB curve is steep over black), round it and over it
# in one world of a black sky and ground (where the pitch moves
# nothing behind the cloud); and 30° apart they do change (so the bound means something).
# Three clouds in one frame are, third by third, each cloud's frame alone (below).
# (The 24 was 20 until the billboard's vertices followed its depth pictures more finely,
# 2026-12-24: then the silhouette moves with the eye as it should, and from 50° below one
# step moved the top edge by part of a pixel, 2 → 24 in the pixel it crossed.)
# Usage: oct_continuity.sh CLOUDSCENE PNG_DIFF WORLD_DIR
set -u
cloudscene=$1
png_diff=$2
world=$3
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
. "$(dirname "$0")/../cli/lib.sh"   # work, fail, expect, err_has, finish
region=100,30,220,150   # the blob at 100 units, centred
walk() { # NAME SCENE AWK-PATH MAX-BOUND MEAN-BOUND
    local name=$1 max=$4 mean=$5 n worst_max=0 worst_mean=0 r
    mkdir "$work/$name"
    awk "$3" >"$work/$name.path"
    expect 0 "$cloudscene" "$world/$2" --headless --size 320x180 --path "$work/$name.path" -o "$work/$name/f%02d.png"
    n=$(wc -l <"$work/$name.path")
    for ((i = 0; i + 1 < n; i++)); do
        a=$work/$name/f$(printf %02d "$i").png b=$work/$name/f$(printf %02d $((i + 1))).png
        r=$("$png_diff" --max "$max" --mean "$mean" --region "$region" "$a" "$b") || fail "$name: step $i: $r (bound max $max mean $mean)"
        set -- $r
        [ "${2:-0}" -gt "$worst_max" ] && worst_max=$2
        worst_mean=$(awk -v a="$worst_mean" -v b="${4:-0}" 'BEGIN { print (b > a ? b : a) }')
    done
    echo "$name: worst step max $worst_max/255, mean $worst_mean/255 over $((n - 1)) steps"
    r=$("$png_diff" --region "$region" "$work/$name/f00.png" "$work/$name/f15.png")
    set -- $r
    [ "${2:-0}" -gt 16 ] || fail "$name: 30° apart the cloud should look different ($r)"
}
# the blob's centre is at <256, 220, 256>; the ground is flat (height 0)
horizontal='BEGIN { for (i = 0; i < 46; i++) { a = 100 + 2 * i; r = a * 3.14159265358979 / 180;
    printf "%.6f %.6f 220 %.6f 0\n", 256 + 100 * sin(r), 256 + 100 * cos(r), a + 180 } }'
vertical='BEGIN { for (i = 0; i < 68; i++) { e = -60 + 2 * i; r = e * 3.14159265358979 / 180;
    printf "%.6f %.6f %.6f 0 %.6f\n", 256, 256 - 100 * cos(r), 220 + 100 * sin(r), -e } }'
walk thesis_round oct_level.scene "$horizontal" 12 0.8
walk world_round oct_black.scene "$horizontal" 24 0.5
walk world_over oct_black.scene "$vertical" 24 0.5

# Several octahedral clouds in one frame: their billboards are prepared on two threads
# before any is drawn (scene.c, oct_prepare_all), each from its own cloud. Three blobs
# side by side in the black world, apart on the screen, the middle one baked otherwise
# (nishita, so that clouds drawn from each other's vertices would show): each third of
# the frame of all three is byte for byte the frame of its cloud alone, and black
# elsewhere in that one.
grep -v '^cloud ' "$world/oct_black.scene" >"$work/none.scene"
cp "$work/none.scene" "$work/three.scene"
bands=("0,0,107,180" "107,0,214,180" "214,0,320,180") # +x is on the left, looking along +z
xs=(362 256 150)
sets=(owblob-views/wblob.views oblob-views/blob.views owblob-views/wblob.views)
for k in 0 1 2; do
    line="cloud $world/${sets[$k]} position <${xs[$k]}, 220, 256>"
    { cat "$work/none.scene"; echo "$line"; } >"$work/one$k.scene"
    echo "$line" >>"$work/three.scene"
done
for name in none three one0 one1 one2; do
    expect 0 "$cloudscene" "$work/$name.scene" --headless --size 320x180 -o "$work/$name.png"
done
for k in 0 1 2; do
    r=$("$png_diff" --max 0 --region "${bands[$k]}" "$work/three.png" "$work/one$k.png") ||
        fail "three clouds: cloud $k's third differs from the frame of it alone: $r"
    r=$("$png_diff" --region "${bands[$k]}" "$work/one$k.png" "$work/none.png")
    set -- $r
    [ "${2:-0}" -gt 64 ] || fail "three clouds: cloud $k is not in its third of the frame ($r)"
    for b in 0 1 2; do
        [ "$b" -eq "$k" ] && continue
        r=$("$png_diff" --max 0 --region "${bands[$b]}" "$work/one$k.png" "$work/none.png") ||
            fail "three clouds: cloud $k reaches into third $b: $r"
    done
done
echo "three clouds: each third of the frame is its cloud's own"
finish cli.scene_octahedral
