#!/usr/bin/env bash
# cli.scene_fly_into — flying straight through a cloud (issue 16), headless, 320x180:
# the eye walks along z through the blob's centre in steps of 1/128 of its box, from
# outside its billboard's fade to beyond its far side, in one world of a black sky and
# ground (only the cloud and its fog change). Between two steps the frame changes by at
# most 32/255 in any pixel and 14/255 on average — there is no jump where the billboard
# starts to fade, where the eye crosses the box or where the quad would be, and the
# largest mean step is the eye leaving the dense core (σ ≈ 0.46 per unit there: a quarter
# unit of it is a ninth of a mean free path); from outside the fade to the box's face (44
# units) the frames do differ (so the bound says something). Deep inside, the frame is the fog of the cloud's own baked light:
# world_check inside pins its mean to the inside field's source along the line of sight
# within 2 codes, at the centre and 6 units before it. The same walk in the thesis look
# (a nishita set, tone-mapped fog) keeps the same bounds.
# Usage: fly_into.sh CLOUDSCENE PNG_DIFF WORLD_CHECK WORLD_DIR
set -u
cloudscene=$1
png_diff=$2
world_check=$3
world=$4
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
. "$(dirname "$0")/../cli/lib.sh"   # work, fail, expect, err_has, finish
grep -q '^inside ' "$world/owblob-views/wblob.views" || fail "the full set has no inside field"
grep -q '^inside ' "$world/oblob-views/blob.views" || fail "the nishita set has no inside field"
# the blob's centre is at <256, 220, 256>, its box 32 units a side: z from 240 to 272
awk 'BEGIN { for (i = 0; i <= 480; i++) printf "256 %.4f 220 0 0\n", 196 + 0.25 * i }' >"$work/path"
walk() { # NAME SCENE
    local name=$1 worst_max=0 worst_mean=0 r
    mkdir "$work/$name"
    expect 0 "$cloudscene" "$world/$2" --headless --size 320x180 --path "$work/path" -o "$work/$name/f%03d.png"
    for ((i = 0; i < 480; i++)); do
        a=$work/$name/f$(printf %03d "$i").png b=$work/$name/f$(printf %03d $((i + 1))).png
        r=$("$png_diff" --max 32 --mean 14 "$a" "$b") || fail "$name: step $i (z $(awk -v i=$i 'BEGIN { print 196 + 0.25 * i }')): $r"
        set -- $r
        [ "${2:-0}" -gt "$worst_max" ] && worst_max=$2
        worst_mean=$(awk -v a="$worst_mean" -v b="${4:-0}" 'BEGIN { print (b > a ? b : a) }')
    done
    echo "$name: worst step max $worst_max/255, mean $worst_mean/255 over 480 steps of 0.25"
    # outside the fade (z 196) and at the box's face (z 240) the frames differ
    r=$("$png_diff" "$work/$name/f000.png" "$work/$name/f176.png")
    set -- $r
    awk -v m="${4:-0}" 'BEGIN { exit !(m > 20) }' || fail "$name: entering the cloud should change the frame ($r)"
}
walk world oct_black.scene
# deep inside: z 256 (frame 240) is the centre, z 250 (frame 216) six units before it
expect 0 "$world_check" inside "$work/world/f240.png" "$world/owblob-views/wblob.views" 0 0 0 0 0 1
cat "$work/out"
expect 0 "$world_check" inside "$work/world/f216.png" "$world/owblob-views/wblob.views" 0 0 -6 0 0 1
cat "$work/out"
walk thesis oct_level.scene
finish cli.scene_fly_into
