#!/usr/bin/env bash
# validate_full.sh — issue 7: how far is method full from the Monte-Carlo ground truth
# (pathtrace, all orders)?
#
# Cases: every bundled example (examples/NAME.render with its NAME.cloud, cut to W pixels
# wide by tests/golden/shrink_render.sh, the framing kept) and the made-up scenes in
# bench/validation/ (a dense cloud side lit, back lit — the sun behind the cloud —, front
# lit and seen from below; a thin sheet side and back lit; the dense cloud under a uniform
# and under Preetham's sky), each rendered with
#   pathtrace --order 0 --spp N   (the reference; kept in DIR/ref and reused while its
#                                  render file and spp are unchanged)
#   full      --order 0           (default photons, or --photons P)
#   nishita   --order 3           (the thesis method, for the table's last columns; not
#                                  for the sky cases, which it cannot render)
# and cloudcompare gives the relative RMSE over the reference's covered pixels (RMSE over
# R, G, B divided by their mean) and the largest alpha difference. Beside it stands the
# reference's own relative standard error: the noise floor, the RMSE an exact method would
# show against it; "beyond the noise" is √(RMSE² − noise²), full's own error as far as a
# noisy reference can tell it. "brightness" is mean(full) / mean(pathtrace) over the covered pixels.
# Times are wall clock on this machine, all threads.
#
# Usage: bench/validate_full.sh [--size W] [--spp N] [--photons P] [--seed S] [--out DIR] [CASE...]
#   --size W     picture width of the bundled examples (default 64; the made-up cases are
#                64 x 64 as written)
#   --spp N      reference paths per pixel (default 16384)
#   --photons P  method full's photons (default: its own default)
#   --seed S     method full's seed (default: its own default, 1); the reference keeps its
#                own, so a sweep over S shows how much of full's error is its photons' noise
#   --out DIR    work folder (default build/validate-full)
#   CASE         example or bench/validation names (default: all)
# Binaries from build/release; CLOUDGEN, CLOUDRENDER and CLOUDCOMPARE override them.
set -eu
set -o pipefail
export LC_ALL=C

root=$(cd "$(dirname "$0")/.." && pwd)
width=64
spp=16384
photons=""
seed=""
out=$root/build/validate-full

usage() {
    echo "Usage: bench/validate_full.sh [--size W] [--spp N] [--photons P] [--seed S] [--out DIR] [CASE...]" >&2
    exit 2
}
me=validate_full.sh
# shellcheck source=lib.sh
. "$root/bench/lib.sh"   # die, positive_int, find_binaries

names=()
while [ $# -gt 0 ]; do
    case $1 in
        --size) [ $# -ge 2 ] || usage; positive_int --size "$2"; width=$((10#$2)); shift 2 ;;
        --spp) [ $# -ge 2 ] || usage; positive_int --spp "$2"; spp=$((10#$2)); shift 2 ;;
        --photons) [ $# -ge 2 ] || usage; positive_int --photons "$2"; photons=$((10#$2)); shift 2 ;;
        --seed) [ $# -ge 2 ] || usage; positive_int --seed "$2"; seed=$((10#$2)); shift 2 ;;
        --out) [ $# -ge 2 ] || usage; out=$2; shift 2 ;;
        -h|--help) sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
        --) shift; names+=("$@"); break ;;
        -*) echo "validate_full.sh: unknown option '$1'" >&2; usage ;;
        *) names+=("$1"); shift ;;
    esac
done

find_binaries
# shellcheck source=../tests/golden/shrink_render.sh
. "$root/tests/golden/shrink_render.sh"

if [ ${#names[@]} -eq 0 ]; then
    for render in "$root"/examples/*.render "$root"/bench/validation/*.render; do
        [ -f "$render" ] && names+=("$(basename "$render" .render)")
    done
fi
mkdir -p "$out/ref"
work=$out/work
mkdir -p "$work"

seconds() { # command...: runs it, prints its wall time in seconds
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>"$work/last.err" || { cat "$work/last.err" >&2; die "failed: $*"; }
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
field() { # cloudcompare output, field name → first number after it
    awk -v key="$2" 'index($0, key) == 1 { rest = substr($0, length(key) + 1); split(rest, w, " "); print w[1]; exit }' <<<"$1"
}

table=$out/validation.md
{
    echo "| case | full time | pathtrace noise | relative RMSE full | beyond the noise | max alpha diff | brightness full | relative RMSE nishita | brightness nishita |"
    echo "|---|---|---|---|---|---|---|---|---|"
} >"$table"
worst=0
for name in "${names[@]}"; do
    if [ -f "$root/examples/$name.render" ] && [ -f "$root/examples/$name.cloud" ]; then
        cloud=$root/examples/$name.cloud
        shrink_render "$root/examples/$name.render" "$work/$name.render" "$width" || die "cannot shrink $name.render"
    elif [ -f "$root/bench/validation/$name.render" ]; then
        cp "$root/bench/validation/$name.render" "$work/$name.render"
        data=$(awk 'tolower($1) == "cloud" { print $2; exit }' "$work/$name.render")
        cloud=$root/bench/validation/${data%.txt}.cloud
    else
        die "no case '$name' (examples/$name.render or bench/validation/$name.render)"
    fi
    data=$(awk 'tolower($1) == "cloud" { print $2; exit }' "$work/$name.render")
    [ -f "$work/$data" ] && [ "$work/$data" -nt "$cloud" ] || "$cloudgen" "$cloud" -o "$work/$data" >/dev/null
    # the reference: reused while the render file and spp are the same (remove DIR/ref
    # after a change to the path tracer)
    key=$(sha1sum <"$work/$name.render" | cut -c1-12)-$spp
    ref=$out/ref/$name-$key.exr
    if [ ! -f "$ref" ]; then
        echo "validate_full.sh: $name: path tracing the reference ($spp paths per pixel)..." >&2
        "$cloudrender" "$work/$name.render" --method pathtrace --order 0 --spp "$spp" \
            -o "$ref.tmp.exr" 2>"$ref.noise" || { cat "$ref.noise" >&2; die "pathtrace failed on $name"; }
        mv "$ref.tmp.exr" "$ref"
    fi
    # its relative standard error, as cloudrender printed it
    noise=$(sed -n 's/.*relative standard error \([0-9.]*\) %.*/\1 %/p' "$ref.noise")
    full_args=(--method full --order 0 -q)
    [ -n "$photons" ] && full_args+=(--photons "$photons")
    [ -n "$seed" ] && full_args+=(--seed "$seed")
    t_full=$(seconds "$cloudrender" "$work/$name.render" "${full_args[@]}" -o "$work/$name.full.exr")
    cmp=$("$cloudcompare" "$work/$name.full.exr" "$ref")
    rel=$(field "$cmp" "relative RMSE RGB")
    alpha=$(field "$cmp" "max |diff| alpha")
    ref_mean=$(awk '/relative RMSE RGB/ { sub(/.*mean /, ""); sub(/\)/, ""); print; exit }' <<<"$cmp")
    back=$("$cloudcompare" "$ref" "$work/$name.full.exr")
    full_mean=$(awk '/relative RMSE RGB/ { sub(/.*mean /, ""); sub(/\)/, ""); print; exit }' <<<"$back")
    if grep -qi '^ *sky' "$work/$name.render"; then
        nrel="—"
        nbright="—"
    else
        "$cloudrender" "$work/$name.render" --method nishita --order 3 -q -o "$work/$name.nishita.exr" 2>"$work/last.err" ||
            { cat "$work/last.err" >&2; die "nishita failed on $name"; }
        ncmp=$("$cloudcompare" "$work/$name.nishita.exr" "$ref")
        nrel=$(awk -v r="$(field "$ncmp" "relative RMSE RGB")" 'BEGIN { printf "%.1f %%", 100 * r }')
        nback=$("$cloudcompare" "$ref" "$work/$name.nishita.exr")
        nmean=$(awk '/relative RMSE RGB/ { sub(/.*mean /, ""); sub(/\)/, ""); print; exit }' <<<"$nback")
        nbright=$(awk -v a="$nmean" -v b="$ref_mean" 'BEGIN { printf "%.3f", a / b }')
    fi
    beyond=$(awk -v r="$rel" -v n="${noise% %}" 'BEGIN { e = (100 * r) ^ 2 - n ^ 2; printf "%.2f %%", (e > 0 ? sqrt(e) : 0) }')
    printf '| %s | %s s | %s | %s | %s | %s | %s | %s | %s |\n' "$name" "$t_full" "$noise" \
        "$(awk -v r="$rel" 'BEGIN { printf "%.2f %%", 100 * r }')" "$beyond" "$alpha" \
        "$(awk -v a="$full_mean" -v b="$ref_mean" 'BEGIN { printf "%.3f", a / b }')" "$nrel" "$nbright" | tee -a "$table"
    worst=$(awk -v a="$worst" -v b="$rel" 'BEGIN { print (b > a ? b : a) }')
done
echo
echo "worst relative RMSE of full: $(awk -v r="$worst" 'BEGIN { printf "%.2f %%", 100 * r }') (table: $table)"
