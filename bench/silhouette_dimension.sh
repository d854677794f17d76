#!/usr/bin/env bash
# silhouette_dimension.sh — issue 15's measure of how cloud-like a silhouette is: the
# box-counting dimension of the edge of each example's side view at 512², old examples and
# the cumulus shape model's beside each other, with the speckle checks.
#
# For every examples/*.cloud with a .render of the same name: cloudgen makes the grid (in
# the format its .render names), the .render is copied with its resolution doubled to 512²
# and its pixel distance halved (the same view, twice the pixels), rendered with method
# nishita at order 1 (alpha = 1 − transmittance is exact for any method and order), and
# bench/silhouette_dimension (built with `--target silhouette_dimension`) thresholds alpha
# at 0.5, box-counts the edge at 2, 4, 8, 16 and 32 px and fits log N against log(1/s)
# over all five sizes; it also prints the fit over 2–8 and 8–32 px, the cloud's span of
# the picture's width (the issue asks ≥ 60 %), the islands under 4 px and, of the grid,
# the fraction of isolated occupied voxels and the mean density step between neighbours.
# It also times the generation of the mediocris (256×192×256, bench_generator), best of 3.
#
# Usage: bench/silhouette_dimension.sh [--threads N] [EXAMPLE.cloud...]
# Release binaries (build/release; CLOUDGEN, CLOUDRENDER, DIMENSION override them).
set -euo pipefail
me=silhouette_dimension.sh
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { echo "usage: bench/$me [--threads N] [EXAMPLE.cloud...]" >&2; exit 2; }
source "$root/bench/lib.sh"
threads=2
clouds=()
while [ $# -gt 0 ]; do
    case $1 in
    --threads) [ $# -ge 2 ] || usage; positive_int --threads "$2"; threads=$2; shift 2 ;;
    -h|--help) usage ;;
    *) clouds+=("$1"); shift ;;
    esac
done
[ ${#clouds[@]} -gt 0 ] || clouds=("$root"/examples/*.cloud)
bin=$root/build/release
cloudgen=${CLOUDGEN:-$bin/src/generator/cloudgen}
cloudrender=${CLOUDRENDER:-$bin/src/renderer/cloudrender}
dimension=${DIMENSION:-$bin/bench/silhouette_dimension}
for b in "$cloudgen" "$cloudrender" "$dimension"; do
    [ -x "$b" ] || die "no executable $b (cmake --preset release && cmake --build --preset release --target cloudgen cloudrender silhouette_dimension)"
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for cloud in "${clouds[@]}"; do
    name=$(basename "$cloud" .cloud)
    render=${cloud%.cloud}.render
    [ -f "$render" ] || { echo "$name: no $render, skipped"; continue; }
    data=$(awk 'tolower($1) == "cloud" { print $2; exit }' "$render")
    "$cloudgen" -j "$threads" "$cloud" -o "$work/$data"
    # The same view at 512²: twice the pixels, half the pixel distance.
    awk '
        tolower($1) == "resolution" { print "resolution 512x512"; next }
        tolower($1) == "pixel" && tolower($2) == "distance" { printf "pixel distance %.9g\n", $3 / 2; next }
        tolower($1) == "method" || tolower($1) == "sky" || tolower($1) == "output" { next }
        { print }' "$render" > "$work/$name.render"
    "$cloudrender" -q -j "$threads" --method nishita --order 1 "$work/$name.render" -o "$work/$name.exr"
    "$dimension" "$work/$name.exr" --grid "$work/$data" | sed "s|$work/||"
done

mediocris=$root/examples/cumulus_mediocris.cloud
bench_generator=${BENCH_GENERATOR:-$bin/bench/bench_generator}
if [ -f "$mediocris" ] && [ -x "$bench_generator" ]; then
    echo "generation of the mediocris (shape cumulus), $threads threads:"
    OMP_NUM_THREADS=$threads "$bench_generator" "$mediocris" --repeat 3 --generate-only --target 2
fi
