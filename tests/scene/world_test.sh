#!/usr/bin/env bash
# scene.world — closed forms of frames of one world (SPEC §10) in the fixture of
# make_fixture.sh, checked by world_check:
#   sky      one_sky.scene looking up (heading 60, pitch 50): each sky pixel is the
#            renderer's sky radiance in its direction, tone-mapped, to 8-bit rounding;
#   flat     one_flat.scene straight down over flat ground of albedo A under a uniform sky S
#            and no sun: every pixel is the tone map of A·S = <0.15, 0.05, 0.08>;
#   faces    one_hills.scene looking down at the hills under that sky: each triangle is
#            A·S·(1 + n_y)/2 + A·L̄·(1 − n_y)/2, n its own normal (the terrain drawn flat, as it
#            is), L̄ the ground's mean radiance (the light of the ground below its horizon);
#   picture  one_black.scene from view 0's camera (64x64, the pictures' 60° field): a cloud
#            over a black world is the tone map of its picture, pixel for pixel;
#   sunlit   the terrain's own shadows (world_terrain_sunlit) for suns 90°, 35°, 12° and 5°
#            high against rays tested exactly against every triangle.
# Usage: world_test.sh CLOUDSCENE WORLD_CHECK WORLD_DIR
set -u
export LC_ALL=C
[ $# -eq 3 ] || { echo "Usage: world_test.sh CLOUDSCENE WORLD_CHECK WORLD_DIR" >&2; exit 2; }
cloudscene=$1
check=$2
world=$3
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
frame() { # frame SCENE SIZE CAMERA OUT
    "$cloudscene" "$world/$1" --headless --size "$2" --camera "$3" -o "$4" 2>"$work/err" ||
        { fail "cloudscene $1: $(head -c 400 "$work/err")"; return 1; }
}
frame one_sky.scene 320x180 256,256,20,60,50 "$work/sky.png" &&
    { "$check" sky "$work/sky.png" 60 50 || fail "the sky is not the renderer's sky"; }
frame one_flat.scene 160x90 256,256,100,0,-89 "$work/flat.png" &&
    { "$check" flat "$work/flat.png" 0.15 0.05 0.08 || fail "flat ground under a uniform sky is not A·S"; }
frame one_hills.scene 160x90 256,256,100,30,-60 "$work/hills.png" &&
    { "$check" faces "$work/hills.png" "$world/one_hills.scene" 256 256 100 30 -60 0.3 0.2 0.1 0.5 0.25 0.8 ||
        fail "hills under a uniform sky are not A·(S·(1 + n_y) + L̄·(1 − n_y))/2 per triangle"; }
frame one_black.scene 64x64 256,156,220,0,0 "$work/picture.png" &&
    { "$check" picture "$work/picture.png" "$world/tblob-views/tblob_view00.exr" || fail "a cloud over black is not its picture"; }
# the terrain's own shadows against an exact test of every triangle: the sun overhead
# shades nothing, a low one much of a hilly terrain
for sun in "90 0 0" "35 135 0" "12 135 20" "5 20 20"; do
    read -r elevation azimuth least <<<"$sun"
    out=$("$check" sunlit 24 16 30 3 "$elevation" "$azimuth") ||
        fail "the terrain's shadows for a sun $elevation° high: $out"
    shaded=$(echo "$out" | sed -n 's/.* \([0-9.]*\) % in some shadow.*/\1/p')
    awk -v s="$shaded" -v l="$least" 'BEGIN { exit !(s != "" && s + 0 >= l + 0) }' ||
        fail "a sun $elevation° high should shade at least $least % of the faces: $out"
    [ "$elevation" != 90 ] || [ "$shaded" = 0.0 ] || fail "a sun overhead shades $shaded % of the faces"
done
[ "$failures" -eq 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
