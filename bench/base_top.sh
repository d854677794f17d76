#!/bin/sh
# base_top.sh — issue 15: the mediocris' base against its top, seen from the side with the
# sun 60 degrees high (examples/cumulus_mediocris.render, method full), and the same with the
# sun straight from the side, without the sky, and from the height of the base.
#   bench/base_top.sh [BUILD]      (default build/release; needs the bench target base_top)
set -eu
build=$(cd "${1:-build/release}" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src/examples/cumulus_mediocris.cloud" "$src/examples/cumulus_mediocris.render" "$work/"
cd "$work"
"$build/src/generator/cloudgen" cumulus_mediocris.cloud -o cumulus_mediocris.vdb >/dev/null
cp cumulus_mediocris.render as_bundled.render
sed 's/^light vector.*/light vector <0.5, -0.866, 0>/' as_bundled.render >sun_from_the_side.render
grep -v '^sky' as_bundled.render >no_sky.render
sed 's/^observer.*/observer <0, 24, -700>/' as_bundled.render >from_the_base.render
for case in as_bundled sun_from_the_side no_sky from_the_base; do
    "$build/src/renderer/cloudrender" "$case.render" --quiet -o "$case.exr"
    printf '%-18s ' "$case"
    "$build/bench/base_top" "$case.exr"
done
