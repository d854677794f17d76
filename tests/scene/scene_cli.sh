#!/usr/bin/env bash
# cli.scene — cloudscene's headless command line in the fixture world (make_fixture.sh):
#  * continuity: a --path of 40 frames walking round the blob 1° apart (azimuth 190°..229°,
#    over the midpoint 202.5° between views 0 and 1 and over view 1 itself at 225°, where
#    the bracketing pair changes), in level.scene (flat ground: the eye keeps its height,
#    so only the cloud's pictures change), the eye 20 below the cloud's centre (so the view
#    from below takes part). Between neighbouring frames, over the cloud's box, the largest
#    difference must stay <= 8/255 and the mean <= 0.5/255. Measured with Mesa llvmpipe:
#    max 3–4/255, mean <= 0.18/255 per step; a hard switch between two views would move
#    the cloud's pixels by tens of codes (the first and last frame, 39° apart, differ by
#    far more, which the script checks too so the bound means something).
#  * F1 moves the clouds and their shadows: from 600 above the ground at pitch −89, the
#    frame after `--keys f1:30` (1 s at the default 1/30 s step: 60 units along −x) against
#    the first, both against the same view without clouds (bare.scene). Perspective: a
#    point at depth D moves 60·f/D pixels, f = 90/tan 30° = 155.9 (60° vertical field, 180
#    rows), towards +column (the screen's right is −x). The shadow (depth ~600) must move
#    15.6 px and the cloud (depth ~380) 24.6 px, each within 2 px, rows within 1 px.
#    (The two differ: the same world shift looks larger nearer the eye.)
#  * bad input: exit codes, messages (file:line:col), no partial frames.
#  * -o PATTERN with --keys: one frame per step.
# Usage: scene_cli.sh CLOUDSCENE PNG_DIFF WORLD_DIR
set -u
export LC_ALL=C
cloudscene=$1
png_diff=$2
world=$3
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
. "$(dirname "$0")/../cli/lib.sh"   # work, fail, expect, err_has, finish
size=(--size 320x180)

# --- continuity round the blob ---------------------------------------------------------
awk 'BEGIN { for (i = 0; i < 40; i++) { a = 190 + i; r = a * 3.14159265358979 / 180;
             printf "%.6f %.6f 200 %.6f 0\n", 256 + 100 * sin(r), 256 + 100 * cos(r), a + 180 } }' >"$work/walk.path"
mkdir "$work/walk"
expect 0 "$cloudscene" "$world/level.scene" --headless "${size[@]}" --path "$work/walk.path" -o "$work/walk/f%02d.png"
[ -f "$work/walk/f39.png" ] && [ ! -f "$work/walk/f40.png" ] || fail "--path of 40 lines did not write f00..f39"
region=115,40,205,130   # the blob's quad, 48 units at 100: ±37 px about the centre
worst_max=0 worst_mean=0
for i in $(seq 0 38); do
    a=$work/walk/f$(printf %02d "$i").png b=$work/walk/f$(printf %02d $((i + 1))).png
    if ! r=$("$png_diff" --max 8 --mean 0.5 --region "$region" "$a" "$b"); then
        fail "continuity: azimuth $((190 + i))° -> $((191 + i))°: $r (bound max 8 mean 0.5)"
    fi
    set -- $r
    [ "${2:-0}" -gt "$worst_max" ] && worst_max=$2
    worst_mean=$(awk -v a="$worst_mean" -v b="${4:-0}" 'BEGIN { print (b > a ? b : a) }')
done
echo "continuity: worst step max $worst_max/255, mean $worst_mean/255"
r=$("$png_diff" --region "$region" "$work/walk/f00.png" "$work/walk/f39.png")
set -- $r
[ "${2:-0}" -gt 16 ] || fail "continuity: 39° apart the cloud should look different ($r): the test would not see a jump"

# --- F1: the clouds and their shadows move together ------------------------------------
cam=(--camera 330,330,600,0,-89)
expect 0 "$cloudscene" "$world/bare.scene" --headless "${size[@]}" "${cam[@]}" -o "$work/bare.png"
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" "${cam[@]}" -o "$work/f1-before.png"
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" "${cam[@]}" --keys f1:30 -o "$work/f1-after.png"
centroid() { # centroid REGION FRAME : "X Y N" of the pixels that differ from the bare frame
    "$png_diff" --centroids --region "$1" "$work/bare.png" "$2" | awk '{ print $10, $11, $12 }'
}
shadow_region=125,55,190,100 cloud_region=165,100,240,148
read -r sx0 sy0 sn0 <<<"$(centroid $shadow_region "$work/f1-before.png")"
read -r sx1 sy1 sn1 <<<"$(centroid $shadow_region "$work/f1-after.png")"
read -r cx0 cy0 cn0 <<<"$(centroid $cloud_region "$work/f1-before.png")"
read -r cx1 cy1 cn1 <<<"$(centroid $cloud_region "$work/f1-after.png")"
echo "F1: shadow ($sx0, $sy0) -> ($sx1, $sy1), cloud ($cx0, $cy0) -> ($cx1, $cy1)"
for n in "$sn0" "$sn1" "$cn0" "$cn1"; do
    [ "${n:-0}" -ge 20 ] || fail "F1: too few shadow/cloud pixels found ($sn0 $sn1 $cn0 $cn1)"
done
awk -v a="$sx0" -v b="$sx1" -v ay="$sy0" -v by="$sy1" -v want=15.59 'BEGIN {
    d = b - a; exit !(d > want - 2 && d < want + 2 && (by - ay) < 1 && (ay - by) < 1) }' ||
    fail "F1: the shadow moved by ($sx1 - $sx0, $sy1 - $sy0) px, wanted (15.6 ± 2, 0 ± 1)"
awk -v a="$cx0" -v b="$cx1" -v ay="$cy0" -v by="$cy1" -v want=24.61 'BEGIN {
    d = b - a; exit !(d > want - 2 && d < want + 2 && (by - ay) < 1 && (ay - by) < 1) }' ||
    fail "F1: the cloud moved by ($cx1 - $cx0, $cy1 - $cy0) px, wanted (24.6 ± 2, 0 ± 1)"
# F2 for the same time brings everything back
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" "${cam[@]}" --keys f1:30,f2:30 -o "$work/f1f2.png"
"$png_diff" --max 0 "$work/f1f2.png" "$work/f1-before.png" >/dev/null || fail "F1 then F2 for as long does not give the first frame back"

# --- -o PATTERN with --keys: one frame per step ----------------------------------------
mkdir "$work/keys"
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" --keys up:3,wait:2 -o "$work/keys/k%04d.png"
for i in 0 1 2 3 4; do
    [ -s "$work/keys/k000$i.png" ] || fail "--keys up:3,wait:2 -o k%04d.png: no k000$i.png"
done
[ -e "$work/keys/k0005.png" ] && fail "--keys up:3,wait:2 wrote more than 5 frames"
"$png_diff" --max 0 "$work/keys/k0002.png" "$work/keys/k0004.png" >/dev/null || fail "frames after 'wait' differ from the last move's"
"$png_diff" --max 0 "$work/keys/k0000.png" "$work/keys/k0002.png" >/dev/null && fail "moving forward does not change the frame"
# without a pattern: the last frame only
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" --keys up:3,wait:2 -o "$work/keys/last.png"
"$png_diff" --max 0 "$work/keys/last.png" "$work/keys/k0004.png" >/dev/null || fail "--keys without a pattern: not the last step's frame"

# --- bad input ---------------------------------------------------------------------------
expect 1 "$cloudscene" "$work/missing.scene" --headless -o "$work/x.png"
err_has "missing.scene"
[ -e "$work/x.png" ] && fail "a missing scene still wrote a frame"
printf 'scene\nterrain size 33 spacing 16\nsun <1, 2, 1>\n' >"$work/bad.scene"
expect 1 "$cloudscene" "$work/bad.scene" --headless -o "$work/x.png"
grep -qE 'bad\.scene:3:[0-9]+: error' "$work/err" || fail "malformed scene: no file:line:col: $(head -c 300 "$work/err")"
printf 'scene\nterrain size 33 spacing 16\nsun <1, -2, 1>\ncloud nowhere/none.views position <1, 2, 3>\n' >"$work/nomanifest.scene"
expect 1 "$cloudscene" "$work/nomanifest.scene" --headless -o "$work/x.png"
err_has "none.views"
cp -r "$world/blob-views" "$work/broken-views"
rm "$work/broken-views/blob_view03.png"
printf 'scene\nterrain size 33 spacing 16\nsun <1, -2, 1>\ncloud broken-views/blob.views position <1, 200, 3>\n' >"$work/nopicture.scene"
expect 1 "$cloudscene" "$work/nopicture.scene" --headless -o "$work/x.png"
err_has "blob_view03.png"
[ -e "$work/x.png" ] && fail "a failed load still wrote a frame"
expect 2 "$cloudscene" "$world/world.scene" --headless --size 10x10 -o "$work/x.png"
err_has "--size"
expect 2 "$cloudscene" "$world/world.scene" --headless --keys bogus:3 -o "$work/x.png"
err_has "--keys"
expect 2 "$cloudscene" "$world/world.scene" --headless --camera 1,2,3,4 -o "$work/x.png"
err_has "--camera"
printf '256 100 50 0 0\n# a comment\n256 110 50 0 0\n256 120 fifty 0 0\n' >"$work/bad.path"
mkdir "$work/badpath"
expect 1 "$cloudscene" "$world/world.scene" --headless "${size[@]}" --path "$work/bad.path" -o "$work/badpath/p%d.png"
err_has "bad.path:4:"
[ -e "$work/badpath/p2.png" ] && fail "a bad path line still wrote its frame"
[ -e "$work/x.png" ] && fail "a refused command line wrote a frame"
# no display: the message points at --headless
expect 1 env -u DISPLAY -u WAYLAND_DISPLAY "$cloudscene" "$world/world.scene" "${size[@]}"
err_has "--headless"
# a failed frame write leaves nothing behind and an existing target unchanged
mkdir "$work/target.png" "$work/clean"
expect 1 "$cloudscene" "$world/world.scene" --headless "${size[@]}" -o "$work/target.png"
[ -d "$work/target.png" ] || fail "a failed write replaced the directory in its way"
expect 1 "$cloudscene" "$world/world.scene" --headless "${size[@]}" -o "$work/clean/no/such/dir/f.png"
[ -z "$(ls -A "$work/clean")" ] || fail "a failed write left files: $(ls -A "$work/clean")"
# nothing but the directory may be left beside target.png
left=$(ls -A "$work" | grep -v -E '^(walk|walk\.path|keys|bare\.png|f1-before\.png|f1-after\.png|f1f2\.png|out|err|bad\.scene|nomanifest\.scene|broken-views|nopicture\.scene|bad\.path|badpath|target\.png|clean)$')
[ -z "$left" ] || fail "failed writes left files in the output folder: $left"

# Pictures larger than the texture limit are tiled, with a one-texel border copied from
# the neighbours, so a tiled picture looks exactly like a whole one (the fixture's pictures
# are 64 x 64: 16 gives 5 x 5 tiles of 14 texels, 34 gives 2 x 2 of 32).
mkdir "$work/tiles"
expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" --camera 256,156,220,0,0 -o "$work/tiles/whole.png"
for limit in 16 34; do
    expect 0 "$cloudscene" "$world/world.scene" --headless "${size[@]}" --camera 256,156,220,0,0 \
        --max-texture "$limit" -o "$work/tiles/t$limit.png"
    "$png_diff" --max 1 "$work/tiles/t$limit.png" "$work/tiles/whole.png" >"$work/out" 2>&1 ||
        fail "tiles of at most $limit texels differ from the whole picture: $(cat "$work/out")"
done

# A set placed twice is loaded once and shared: the frame is the one where the second
# cloud's set is a copy in its own folder (ring and octahedral sets, thesis look and one
# world), and the fly-through's fog and culling work on the shared state alike.
for set in blob-views/blob.views owblob-views/wblob.views; do
    folder=${set%%/*}
    rm -rf "$work/twice" && mkdir "$work/twice"
    cp -r "$world/$folder" "$work/twice/$folder" && cp -r "$world/$folder" "$work/twice/copy-$folder"
    base='scene
terrain size 33 spacing 16 height 0 seed 1
sun <1, -2, 1>
window 320x180'
    [ "$folder" = owblob-views ] && base="$base
sky preetham turbidity 3"   # one world; the ring set in the thesis look
    { echo "$base"; echo "cloud $set position <256, 220, 256>"; echo "cloud $set position <330, 260, 300>"; } >"$work/twice/shared.scene"
    { echo "$base"; echo "cloud $set position <256, 220, 256>"; echo "cloud copy-$set position <330, 260, 300>"; } >"$work/twice/copied.scene"
    expect 0 "$cloudscene" "$work/twice/shared.scene" --headless "${size[@]}" --camera 256,150,220,20,5 -o "$work/twice/shared.png"
    expect 0 "$cloudscene" "$work/twice/copied.scene" --headless "${size[@]}" --camera 256,150,220,20,5 -o "$work/twice/copied.png"
    "$png_diff" --max 0 "$work/twice/shared.png" "$work/twice/copied.png" >"$work/out" 2>&1 ||
        fail "$set placed twice differs from a copy placed beside it: $(cat "$work/out")"
done

# The clouds' layer (--cloud-layer): half draws them at half the frame's width and height
# and composites them over sky and terrain. Its frame of one_cloud.scene is within 48
# codes and a mean of 0.08 of the full one's (measured: 44 and 0.039 at 320x180, where a
# layer misplaced by one of its pixels gives 84 and 0.28); also at 640x480, within 24 and
# 0.02 (measured 22 and 0.010). Without the option the frame is the full layer's, byte
# for byte; a word other than the two is refused, and no frame is written.
mkdir "$work/layer"
cam=(--camera 256,156,220,0,5)
for run in "320x180 full" "320x180 half" "320x180 -" "640x480 full" "640x480 half"; do
    read -r frame_size where <<<"$run"
    option=(--cloud-layer "$where")
    [ "$where" = - ] && option=()
    expect 0 "$cloudscene" "$world/one_cloud.scene" --headless --size "$frame_size" "${cam[@]}" "${option[@]}" \
        -o "$work/layer/$frame_size-$where.png"
done
"$png_diff" --max 48 --mean 0.08 "$work/layer/320x180-half.png" "$work/layer/320x180-full.png" >"$work/out" 2>&1 ||
    fail "the half layer's frame is too far from the full one's: $(cat "$work/out")"
"$png_diff" --max 24 --mean 0.02 "$work/layer/640x480-half.png" "$work/layer/640x480-full.png" >"$work/out" 2>&1 ||
    fail "the half layer's frame at 640x480 is too far from the full one's: $(cat "$work/out")"
"$png_diff" --max 0 "$work/layer/320x180-half.png" "$work/layer/320x180-full.png" >/dev/null 2>&1 &&
    fail "--cloud-layer half gives the full layer's frame"
"$png_diff" --max 0 "$work/layer/320x180--.png" "$work/layer/320x180-full.png" >/dev/null 2>&1 ||
    fail "without --cloud-layer the frame is not the full layer's"
expect 2 "$cloudscene" "$world/one_cloud.scene" --headless "${size[@]}" --cloud-layer quarter -o "$work/layer/bad.png"
err_has "--cloud-layer wants full or half, not 'quarter'"
[ ! -e "$work/layer/bad.png" ] || fail "a refused --cloud-layer left a frame"

finish cli.scene
