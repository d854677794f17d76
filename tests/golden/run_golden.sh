#!/usr/bin/env bash
# golden.NAME — golden-image regression for the bundled examples.
#
# For each examples/NAME.cloud that has an examples/NAME.render: generate the grid with
# cloudgen into a temporary folder, copy NAME.render there with its resolution cut to 96
# pixels wide (the aspect kept: 256x256 -> 96x96, 256x160 -> 96x60) and its pixel distance
# scaled by the same factor (256/96), so the framing stays the one of the full-size
# picture, render NAME.exr and compare it with tests/golden/NAME.exr.
#
# Tolerances: --max-relative-rmse 0.002 --max-alpha-abs 1e-4. The renderer is
# deterministic: on one machine its output is the same bytes for any thread count, so on
# the machine that made the goldens the differences are exactly 0. The tolerance only
# absorbs what legitimately differs between machines: libm (expf, powf, ... are not
# correctly rounded and differ between C libraries and versions) and the compiler's
# choices (vectorised loops, other instruction sequences). Those move radiance by far
# less than 0.2 % RMS and alpha (a transmittance) by far less than 1e-4; a change to the
# physics, the camera or the file formats moves them by much more.
#
# On a failure the render and the difference image (|test - golden|, from cloudcompare
# --diff) are kept in ./golden-failures/ (the current folder: CTest runs this in the
# build tree) and their paths printed.
#
# --update regenerates: the new renders are written into tests/golden/ instead of being
# compared. Only do that when a picture is meant to change, and say why in the commit
# that changes the goldens. (`cmake --build BUILD --target golden-update` does it for all.)
#
# Usage: run_golden.sh [--update] CLOUDGEN CLOUDRENDER CLOUDCOMPARE SOURCE_DIR [NAME]
#        (without NAME: every example that has a .render file)
set -u
export LC_ALL=C

update=0
if [ "${1:-}" = "--update" ]; then
    update=1
    shift
fi
if [ $# -lt 4 ] || [ $# -gt 5 ]; then
    echo "Usage: run_golden.sh [--update] CLOUDGEN CLOUDRENDER CLOUDCOMPARE SOURCE_DIR [NAME]" >&2
    exit 2
fi
cloudgen=$1
cloudrender=$2
cloudcompare=$3
src=$4
golden_dir=$src/tests/golden
width=96                    # the golden width in pixels
max_relative_rmse=0.002
max_alpha_abs=1e-4

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

if [ $# -eq 5 ]; then
    names=("$5")
else
    names=()
    for render in "$src"/examples/*.render; do
        name=$(basename "$render" .render)
        [ -f "$src/examples/$name.cloud" ] && names+=("$name")
    done
    [ ${#names[@]} -gt 0 ] || { echo "FAIL: no examples/NAME.render with a NAME.cloud in $src" >&2; exit 1; }
fi

. "$(dirname "$0")/shrink_render.sh"   # shrink_render IN OUT WIDTH

for name in "${names[@]}"; do
    cloud=$src/examples/$name.cloud
    params=$src/examples/$name.render
    if [ ! -f "$cloud" ] || [ ! -f "$params" ]; then
        fail "$name: needs examples/$name.cloud and examples/$name.render"
        continue
    fi
    dir=$work/$name
    mkdir "$dir"
    # The parameter file names its data file relative to its own folder; give it the
    # name it asks for (the `cloud` line's first word), not an assumed one.
    data=$(sed -n 's/^[[:space:]]*[Cc][Ll][Oo][Uu][Dd][[:space:]]\{1,\}\([^[:space:]<#]\{1,\}\).*/\1/p' "$params" | head -n 1)
    if [ -z "$data" ] || [ "${data#/}" != "$data" ]; then
        fail "$name: cannot find a relative data file name on the 'cloud' line of $params"
        continue
    fi
    mkdir -p "$(dirname "$dir/$data")"
    if ! "$cloudgen" "$cloud" -o "$dir/$data" 2>"$dir/gen.err"; then
        fail "$name: cloudgen failed: $(head -c 500 "$dir/gen.err")"
        continue
    fi
    if ! shrink_render "$params" "$dir/$name.render" "$width" 2>"$dir/shrink.err"; then
        fail "$(cat "$dir/shrink.err")"
        continue
    fi
    if ! "$cloudrender" --quiet "$dir/$name.render" -o "$dir/$name.exr" 2>"$dir/render.err"; then
        fail "$name: cloudrender failed: $(head -c 500 "$dir/render.err")"
        continue
    fi

    if [ "$update" -eq 1 ]; then
        if cp "$dir/$name.exr" "$golden_dir/$name.exr"; then
            echo "updated $golden_dir/$name.exr ($(wc -c <"$golden_dir/$name.exr") bytes, $(grep -i '^resolution' "$dir/$name.render"))"
        else
            fail "$name: cannot write $golden_dir/$name.exr"
        fi
        continue
    fi

    golden=$golden_dir/$name.exr
    if [ ! -f "$golden" ]; then
        fail "$name: no golden image $golden (make it with: run_golden.sh --update ... $name)"
        continue
    fi
    if "$cloudcompare" --max-relative-rmse "$max_relative_rmse" --max-alpha-abs "$max_alpha_abs" \
        --diff "$dir/$name.diff.exr" "$dir/$name.exr" "$golden" >"$dir/compare.out" 2>"$dir/compare.err"; then
        echo "golden.$name: within tolerance ($(grep '^relative RMSE' "$dir/compare.out" | sed 's/ (.*//;s/  */ /g'))"
        # A pass clears what an earlier failure left.
        rm -f "golden-failures/$name.exr" "golden-failures/$name.diff.exr" "golden-failures/$name.render"
        rmdir golden-failures 2>/dev/null
    else
        keep=$PWD/golden-failures
        mkdir -p "$keep"
        cp "$dir/$name.exr" "$keep/$name.exr"
        [ -f "$dir/$name.diff.exr" ] && cp "$dir/$name.diff.exr" "$keep/$name.diff.exr"
        cp "$dir/$name.render" "$keep/$name.render"
        cat "$dir/compare.out" >&2
        fail "$name: differs from $golden: $(cat "$dir/compare.err")"
        echo "  render:     $keep/$name.exr" >&2
        [ -f "$keep/$name.diff.exr" ] && echo "  difference: $keep/$name.diff.exr" >&2
        echo "  parameters: $keep/$name.render" >&2
    fi
done

if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
