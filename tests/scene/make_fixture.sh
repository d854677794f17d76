#!/usr/bin/env bash
# make_fixture.sh — the small test world of the scene tests (tests/scene.cmake runs it as
# the CTest fixture `scene_world`; every scene test requires it).
#
# Into DIR: two small clouds made with cloudgen (a 32³ blob and a 24×16×24 one), their view
# sets baked with `cloudrender NAME.render --views 8 --above` (64x64 pictures, the
# observer 100 units from the centre at the cloud's height, light vector <1,-2,1>, the
# ground plane 200 units below the centre), and world.scene: a terrain of 33 × 33 points 16
# apart (x and z from 0 to 512, heights within ±20) with the blob at <256, 220, 256> and the
# flat cloud at <400, 200, 120>; level.scene (the blob over flat ground) and bare.scene
# (no clouds). Views are 45° apart; view 0 is at azimuth 180° (the observer on the −z side
# of the cloud), elevation 0. The blob's shadow lies ~110 units along +x and +z of it.
#
# Usage: make_fixture.sh CLOUDGEN CLOUDRENDER DIR        (a few seconds)
set -u
export LC_ALL=C
if [ $# -ne 3 ]; then
    echo "Usage: make_fixture.sh CLOUDGEN CLOUDRENDER DIR" >&2
    exit 2
fi
cloudgen=$1
cloudrender=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir" || exit 1
die() { echo "FAIL: make_fixture: $*" >&2; exit 1; }

cat >"$dir/blob.cloud" <<'CLOUD'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <31, 31, 31>
noise factor 15
ellipsoid center <16, 15, 16> semiaxis <13, 10, 12> center density 0.9 border density 0.1
ellipsoid center <11, 20, 14> semiaxis <7, 7, 7> center density 0.8 border density 0.1
CLOUD
cat >"$dir/flat.cloud" <<'CLOUD'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <23, 15, 23>
ellipsoid center <12, 8, 12> semiaxis <10, 6, 10> center density 0.7 border density 0.1
CLOUD

# render NAME : NAME.render for NAME.txt, seen from 100 units along −z at the centre's height.
# 64 pixels × 0.0075 at picture plane distance 1: 48 world units wide at the centre; voxels
# of 30 m make the blob optically thick (τ ≈ 10 through its middle), so it looks white.
render() {
    cat >"$dir/$1.render" <<RENDER
render parameters
cloud $1.txt <0, 0, 0>
observer <0, 0, -100>
view direction <0, 0, 1>
light vector <1, -2, 1>
picture plane distance 1.0
pixel distance 0.0075
resolution 64x64
voxel size 30
RENDER
}
for name in blob flat; do
    "$cloudgen" "$dir/$name.cloud" -o "$dir/$name.txt" 2>"$dir/$name.gen.err" ||
        die "cloudgen $name: $(head -c 300 "$dir/$name.gen.err")"
    render "$name"
    (cd "$dir" && "$cloudrender" --quiet "$name.render" --views 8 --above --ground -200) 2>"$dir/$name.views.err" ||
        die "cloudrender --views $name: $(head -c 300 "$dir/$name.views.err")"
    [ -s "$dir/$name-views/$name.views" ] || die "no $name-views/$name.views"
done

# One world (SPEC §10): the blob baked under the sky and sun of the one-world scenes (method
# full, every order, a Preetham sky), and once more by nishita with a 60° field of view
# (64 pixels of 2·tan 30°/64 at distance 1), cloudscene's, so a frame from view 0's camera
# shows its picture pixel for pixel.
sed -e 's/^voxel size 30/voxel size 30\nsky preetham turbidity 3\nmethod full\norder 0\nphotons 200000/' \
    "$dir/blob.render" >"$dir/wblob.render"
sed -e 's/^pixel distance .*/pixel distance 0.018042195912175808/' "$dir/blob.render" >"$dir/tblob.render"
for name in wblob tblob; do
    (cd "$dir" && "$cloudrender" --quiet "$name.render" --views 8 --above --ground -200) 2>"$dir/$name.views.err" ||
        die "cloudrender --views $name: $(head -c 300 "$dir/$name.views.err")"
done

cat >"$dir/world.scene" <<'SCENE'
# the scene tests' world (tests/scene/make_fixture.sh)
scene
terrain size 33 spacing 16 height 20 seed 1
sun <1, -2, 1>
window 320x180
observer <256, 220, 100> heading 0 pitch 0
cloud blob-views/blob.views position <256, 220, 256>
cloud flat-views/flat.views position <400, 200, 120>
SCENE
# level.scene: the blob alone over flat ground (height 0), so a viewer walking round it
# keeps one eye height and only the cloud's pictures change (the continuity test).
sed -e 's/height 20 seed 1/height 0 seed 1/' -e '/flat-views/d' "$dir/world.scene" >"$dir/level.scene"
# oct_level.scene: the same with the blob as an octahedral set (8 x 8 views, 48 px, with
# depth pictures), for continuity round it in the thesis look.
(cd "$dir" && "$cloudrender" --quiet blob.render --views oct:8 --view-size 48 --ground -200 --out-dir oblob-views) \
    2>"$dir/oblob.views.err" || die "cloudrender --views oct:8 blob: $(head -c 300 "$dir/oblob.views.err")"
(cd "$dir" && "$cloudrender" --quiet wblob.render --views oct:8 --view-size 48 --ground -200 --out-dir owblob-views) \
    2>"$dir/owblob.views.err" || die "cloudrender --views oct:8 wblob: $(head -c 300 "$dir/owblob.views.err")"
sed -e 's#blob-views/blob.views#oblob-views/blob.views#' "$dir/level.scene" >"$dir/oct_level.scene"
# oct_black.scene: one world, black sky and ground, so that only the cloud changes
sed -e 's/^window 320x180/window 320x180\nsky uniform <0, 0, 0> below <0, 0, 0>\nground albedo <0, 0, 0>/' \
    -e 's#blob-views/blob.views#owblob-views/wblob.views#' "$dir/level.scene" >"$dir/oct_black.scene"
# bare.scene: the world's terrain without clouds, the reference for finding clouds and
# shadows in a frame.
sed -e '/^cloud /d' "$dir/world.scene" >"$dir/bare.scene"
# one_sky.scene: the bare terrain under a Preetham sky (turbidity 3) and the sun <1,-2,1>.
sed -e 's/^window 320x180/window 320x180\nsky preetham turbidity 3/' "$dir/bare.scene" >"$dir/one_sky.scene"
# one_cloud.scene: the blob baked under that sky, over it.
sed -e 's/^window 320x180/window 320x180\nsky preetham turbidity 3/' -e 's#blob-views/blob.views#wblob-views/wblob.views#' \
    -e '/flat-views/d' "$dir/world.scene" >"$dir/one_cloud.scene"
# one_flat.scene: flat ground of albedo A under a uniform sky S, no sun: radiance A·S.
sed -e 's/height 20 seed 1/height 0 seed 1/' \
    -e 's/^window 320x180/window 320x180\nsky uniform <0.3, 0.2, 0.1> sun colour <0, 0, 0> ground albedo <0.5, 0.25, 0.8>/' \
    "$dir/bare.scene" >"$dir/one_flat.scene"
# one_hills.scene: the hilly terrain of albedo A under a uniform sky S, no sun: each
# triangle A·S·(1 + n_y)/2 and the ground's light (world_check faces).
sed -e 's/^window 320x180/window 320x180\nsky uniform <0.3, 0.2, 0.1> sun colour <0, 0, 0> ground albedo <0.5, 0.25, 0.8>/' \
    "$dir/bare.scene" >"$dir/one_hills.scene"
# one_black.scene: the 60° blob over a black world (black sky, black ground).
sed -e 's/height 20 seed 1/height 0 seed 1/' -e 's#blob-views/blob.views#tblob-views/tblob.views#' -e '/flat-views/d' \
    -e 's/^window 320x180/window 320x180\nsky uniform <0, 0, 0> ground albedo <0, 0, 0>/' \
    "$dir/world.scene" >"$dir/one_black.scene"
echo "scene fixture in $dir"
