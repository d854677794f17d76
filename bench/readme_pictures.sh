#!/usr/bin/env bash
# readme_pictures.sh — the README's first two pictures, made from the bundled examples:
#   docs/images/examples_cumulus.png  cumulus humilis, mediocris, congestus and the
#       stratocumulus, each its .render's view (256²), method full, every order, side by
#       side over black (their side views are taken from the clouds' own height, so over
#       their sky — --background sky — each would have the horizon across its middle, at a
#       different height in each);
#   docs/images/valley_cumulus.png    examples/valley.scene from its observer, headless,
#       640×360, over the view sets ./build.sh demo bakes (oct:16 at 128 px, method full).
#
# Usage: bench/readme_pictures.sh [--baked DIR]
#   --baked DIR  take the grids and view sets from DIR (e.g. build/demo after
#                ./build.sh demo) instead of making them (about 2 minutes on 2 cores)
# Release binaries (build/release, with the bench target montage).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/release
baked=
while [ $# -gt 0 ]; do
    case $1 in
    --baked) [ $# -ge 2 ] || { echo "usage: bench/readme_pictures.sh [--baked DIR]" >&2; exit 2; }
             baked=$(cd "$2" && pwd); shift 2 ;;
    *) echo "usage: bench/readme_pictures.sh [--baked DIR]" >&2; exit 2 ;;
    esac
done
for b in src/generator/cloudgen src/renderer/cloudrender src/scene/cloudscene bench/montage; do
    [ -x "$bin/$b" ] || { echo "no $bin/$b (cmake --build --preset release --target all montage)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root"/examples/*.cloud "$root"/examples/*.render "$root/examples/valley.scene" "$work/"
cd "$work"
clouds=(cumulus_humilis cumulus_mediocris cumulus_congestus stratocumulus)
pictures=()
for cloud in "${clouds[@]}"; do
    data=$(awk '$1 == "cloud" { print $2; exit }' "$cloud.render")
    if [ -n "$baked" ] && [ -e "$baked/$data" ]; then
        cp "$baked/$data" "$data"
    else
        "$bin/src/generator/cloudgen" "$cloud.cloud" -o "$data" >/dev/null
    fi
    "$bin/src/renderer/cloudrender" "$cloud.render" --method full --order 0 --quiet -o "$cloud.exr"
    pictures+=("$cloud.exr")
    if [ -n "$baked" ] && [ -d "$baked/$cloud-views" ]; then
        cp -r "$baked/$cloud-views" .
    else
        "$bin/src/renderer/cloudrender" "$cloud.render" --method full --order 0 --views oct:16 --view-size 128 --quiet
    fi
done
"$bin/bench/montage" "$root/docs/images/examples_cumulus.png" "${pictures[@]}"
"$bin/src/scene/cloudscene" valley.scene --headless --size 640x360 -o "$root/docs/images/valley_cumulus.png"
echo "wrote docs/images/examples_cumulus.png and docs/images/valley_cumulus.png"
