#!/usr/bin/env bash
# validate.sh — issue 4: how far is the thesis method (nishita) from the Monte-Carlo ground
# truth (pathtrace)?
#
# For each bundled example (examples/NAME.render with an examples/NAME.cloud) it generates
# the grid with cloudgen, copies NAME.render with its resolution cut to W pixels wide (the
# aspect kept, `pixel distance` scaled by the same factor so the framing is the full-size
# one; the same copy logic as tests/golden/run_golden.sh), and renders
#   nishita   --order 1, 2, 3
#   pathtrace --order 1, 2, 3 and 0 (all orders), N paths per pixel, one seed for all,
#             the order-0 run with --order-images.
# Each run is timed (wall clock). cloudcompare then gives the relative RMSE (over the
# reference's covered pixels, divided by their mean) of nishita order k against pathtrace
# order k (k = 1, 2, 3: both include every order up to k) and of nishita order 3 against
# pathtrace order 0 (the "unlimited" row: how far the thesis method is from the whole
# truth). Beside each RMSE stands the pathtrace run's own relative standard error (RMS
# per-pixel standard error over the covered pixels / their mean, from its stderr): the
# noise floor, the RMSE an exact method would show against that reference. "brightness"
# is mean(nishita) / mean(pathtrace) over the covered pixels.
#
# The shares of orders 1, 2, 3 and above 3 come from the order-0 run's order images:
# the mean over R, G, B of each order image over the covered pixels divided by the mean
# of the total image over the same pixels. The means are the "mean" that cloudcompare
# prints for its reference image; the script checks that every order image covers the
# same pixels as the total.
#
# For the cumulus example it also writes PNG pictures into DIR: nishita order 3,
# pathtrace all orders, and the cloudcompare --diff image between them.
#
# Usage: bench/validate.sh [--size W] [--spp N] [--out DIR] [NAME...]
#   --size W   picture width in pixels (default 96)
#   --spp N    pathtrace paths per pixel (default 1024)
#   --out DIR  where the PNGs and a copy of the tables go (default build/validate)
#   NAME       examples to run (default: every examples/NAME.render with a NAME.cloud)
# The binaries come from build/release (cmake --preset release && cmake --build --preset
# release); CLOUDGEN, CLOUDRENDER and CLOUDCOMPARE override them.
set -eu
set -o pipefail
export LC_ALL=C

root=$(cd "$(dirname "$0")/.." && pwd)
width=96
spp=1024
out=$root/build/validate
seed=1

usage() {
    echo "Usage: bench/validate.sh [--size W] [--spp N] [--out DIR] [NAME...]" >&2
    exit 2
}
me=validate.sh
# shellcheck source=lib.sh
. "$root/bench/lib.sh"   # die, positive_int, find_binaries

names=()
while [ $# -gt 0 ]; do
    case $1 in
        --size) [ $# -ge 2 ] || usage; positive_int --size "$2"; width=$((10#$2)); shift 2 ;;
        --size=*) positive_int --size "${1#*=}"; width=$((10#${1#*=})); shift ;;
        --spp) [ $# -ge 2 ] || usage; positive_int --spp "$2"; spp=$((10#$2)); shift 2 ;;
        --spp=*) positive_int --spp "${1#*=}"; spp=$((10#${1#*=})); shift ;;
        --out) [ $# -ge 2 ] || usage; out=$2; shift 2 ;;
        --out=*) out=${1#*=}; shift ;;
        -h|--help) sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
        --) shift; names+=("$@"); break ;;
        -*) echo "validate.sh: unknown option '$1'" >&2; usage ;;
        *) names+=("$1"); shift ;;
    esac
done

find_binaries

if [ ${#names[@]} -eq 0 ]; then
    for render in "$root"/examples/*.render; do
        [ -f "$render" ] || continue
        name=$(basename "$render" .render)
        [ -f "$root/examples/$name.cloud" ] && names+=("$name")
    done
    [ ${#names[@]} -gt 0 ] || die "no examples/NAME.render with a NAME.cloud in $root/examples"
fi
for name in "${names[@]}"; do
    [ -f "$root/examples/$name.cloud" ] && [ -f "$root/examples/$name.render" ] ||
        die "$name: needs examples/$name.cloud and examples/$name.render"
done

mkdir -p "$out" || die "cannot make $out"
out=$(cd "$out" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/validate.XXXXXX")
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
pct() { awk -v x="$1" -v d="${2:-2}" 'BEGIN { printf "%.*f %%", d, 100 * x }'; }

. "$root/tests/golden/shrink_render.sh"   # shrink_render IN OUT WIDTH

# compare TEST REF [DIFF] : sets rel (relative RMSE RGB), ref_mean (the reference's mean
# over its covered pixels) and covered (their count).
compare() {
    local args=()
    [ $# -ge 3 ] && args=(--diff "$3")
    "$cloudcompare" "${args[@]}" "$1" "$2" >"$work/compare.out" 2>"$work/compare.err" ||
        die "cloudcompare $1 $2 failed: $(head -c 500 "$work/compare.err")"
    rel=$(sed -n 's/^relative RMSE RGB *\([^ ]*\) .*/\1/p' "$work/compare.out")
    ref_mean=$(sed -n 's/^relative RMSE RGB .*mean \([^ )]*\)).*/\1/p' "$work/compare.out")
    covered=$(sed -n 's/^covered pixels *\([0-9]*\) .*/\1/p' "$work/compare.out")
    [ -n "$rel" ] && [ -n "$ref_mean" ] && [ -n "$covered" ] ||
        die "cannot read cloudcompare's output for $1 $2: $(head -c 500 "$work/compare.out")"
}

# render DIR TAG ARGS... : renders DIR/run.render into DIR/TAG.exr (and DIR/TAG.png), timed
# into t_TAG; the pathtrace runs' relative standard error goes into rse_TAG.
render() {
    local dir=$1 tag=$2 t0 t1 rse
    shift 2
    cp "$dir/run.render" "$dir/$tag.render"
    t0=$(now)
    # No -o: the default output is TAG.exr plus TAG.png in the current folder.
    (cd "$dir" && "$cloudrender" "$@" "$tag.render") 2>"$dir/$tag.err" >/dev/null ||
        die "$name: cloudrender $* failed: $(tr '\r' '\n' <"$dir/$tag.err" | tail -n 5)"
    t1=$(now)
    printf -v "t_$tag" '%s' "$(elapsed "$t0" "$t1")"
    rse=$(tr '\r' '\n' <"$dir/$tag.err" | sed -n 's/.*relative standard error \([0-9.eE+-]*\) %.*/\1/p' | tail -n 1)
    if [ -n "$rse" ]; then
        printf -v "rse_$tag" '%s' "$(awk -v x="$rse" 'BEGIN { printf "%.9g", x / 100 }')"
    fi
}

header="| example | order | nishita time | pathtrace time | pathtrace noise | relative RMSE nishita vs pathtrace | brightness nishita / pathtrace |"
rule="|---|---|---|---|---|---|---|"
share_header="| example | order 1 | order 2 | order 3 | above 3 |"
share_rule="|---|---|---|---|---|"
all_rows=""
share_rows=""
results=$out/tables.md
: >"$results"
emit() { printf '%s\n' "$@" | tee -a "$results"; }

start=$(now)
echo "validate.sh: ${#names[@]} example(s), ${width} pixels wide, $spp paths per pixel, seed $seed, $(nproc 2>/dev/null || echo '?') cores" >&2
for name in "${names[@]}"; do
    dir=$work/$name
    mkdir "$dir"
    params=$root/examples/$name.render
    # The parameter file names its data file relative to its own folder: give it the name
    # it asks for (the `cloud` line's first word).
    data=$(sed -n 's/^[[:space:]]*[Cc][Ll][Oo][Uu][Dd][[:space:]]\{1,\}\([^[:space:]<#]\{1,\}\).*/\1/p' "$params" | head -n 1)
    [ -n "$data" ] && [ "${data#/}" = "$data" ] ||
        die "$name: cannot find a relative data file name on the 'cloud' line of $params"
    mkdir -p "$(dirname "$dir/$data")"
    echo "validate.sh: $name: cloudgen" >&2
    "$cloudgen" "$root/examples/$name.cloud" -o "$dir/$data" 2>"$dir/gen.err" ||
        die "$name: cloudgen failed: $(head -c 500 "$dir/gen.err")"
    shrink_render "$params" "$dir/run.render" "$width" || die "cannot shrink $params"

    for k in 1 2 3; do
        echo "validate.sh: $name: nishita order $k" >&2
        render "$dir" "n$k" --quiet --method nishita --order "$k"
    done
    for k in 1 2 3 0; do
        echo "validate.sh: $name: pathtrace order $k, $spp paths per pixel" >&2
        extra=()
        [ "$k" -eq 0 ] && extra=(--order-images)
        render "$dir" "p$k" --method pathtrace --order "$k" --spp "$spp" --seed "$seed" "${extra[@]}"
    done

    # RMSE per order; the brightness ratio from the two means (the same covered pixels:
    # both methods give the same alpha, checked through the covered counts).
    rows=""
    for k in 1 2 3 0; do
        nk=$k
        [ "$k" -eq 0 ] && nk=3
        compare "$dir/n$nk.exr" "$dir/p$k.exr"
        rel_k=$rel pt_mean=$ref_mean pt_cov=$covered
        compare "$dir/p$k.exr" "$dir/n$nk.exr"
        [ "$covered" -eq "$pt_cov" ] || echo "validate.sh: warning: $name order $k: nishita covers $covered pixels, pathtrace $pt_cov" >&2
        ratio=$(awk -v a="$ref_mean" -v b="$pt_mean" 'BEGIN { printf "%.3f", (b > 0 ? a / b : 0) }')
        tn=t_n$nk tp=t_p$k rp=rse_p$k
        label=$k
        [ "$k" -eq 0 ] && label="unlimited (nishita 3)"
        rows+="| $name | $label | ${!tn} s | ${!tp} s | $(pct "${!rp:-nan}") | $(pct "$rel_k") | $ratio |"$'\n'
    done
    all_rows+=$rows

    # Shares of the light by order, from the order-0 run's order images.
    compare "$dir/p0.exr" "$dir/p0.exr"
    total=$ref_mean total_cov=$covered
    share_row="| $name |"
    for k in 1 2 3 4plus; do
        [ -f "$dir/p0.order$k.exr" ] || die "$name: pathtrace --order-images wrote no p0.order$k.exr"
        compare "$dir/p0.exr" "$dir/p0.order$k.exr"
        [ "$covered" -eq "$total_cov" ] ||
            die "$name: order image $k covers $covered pixels, the total $total_cov: the shares would mix pixel sets"
        share_row+=" $(awk -v a="$ref_mean" -v t="$total" 'BEGIN { printf "%.1f %%", (t > 0 ? 100 * a / t : 0) }') |"
    done
    share_rows+=$share_row$'\n'

    emit "" "### $name ($(sed -n 's/^resolution //p' "$dir/run.render"), $spp paths per pixel)" "" "$header" "$rule"
    printf '%s' "$rows" | tee -a "$results"
    emit "" "$share_header" "$share_rule" "$share_row"

    if [ "$name" = cumulus ]; then
        cp "$dir/n3.png" "$out/cumulus_nishita_order3.png"
        cp "$dir/p0.png" "$out/cumulus_pathtrace_all.png"
        compare "$dir/n3.exr" "$dir/p0.exr" "$out/cumulus_diff.png"
        pictures="$out/cumulus_nishita_order3.png $out/cumulus_pathtrace_all.png $out/cumulus_diff.png"
    fi
done
end=$(now)

emit "" "### all examples ($width pixels wide, $spp paths per pixel, seed $seed)" "" "$header" "$rule"
printf '%s' "$all_rows" | tee -a "$results"
emit "" "Share of the light (order-0 pathtrace run, mean over the covered pixels):" "" "$share_header" "$share_rule"
printf '%s' "$share_rows" | tee -a "$results"
emit "" "Whole run: $(elapsed "$start" "$end") s wall clock."
if [ -n "${pictures:-}" ]; then
    echo ""
    echo "Pictures (cumulus: nishita order 3, pathtrace all orders, |difference|):"
    for p in $pictures; do echo "  $p"; done
fi
echo "Tables also in $results"
