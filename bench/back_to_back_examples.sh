#!/bin/sh
# back_to_back_examples.sh — issues 15 and 16's speed targets with two builds of
# cloudrender, alternated, so that a change can be shown to pay on a busy machine.
#
#   bench/back_to_back_examples.sh OLD/cloudrender NEW/cloudrender [RUNS]
#
# Cases (method full, all threads, the examples' own .render files):
#   mediocris  examples/cumulus_mediocris at 512^2 (resolution doubled, pixel distance
#              halved; issue 15: <= 10 s on 2 cores)
#   oct16      examples/cumulus_humilis --views oct:16 --view-size 128 (issue 16: the bake
#              <= 30 s on 2 cores)
# RUNS times each (default 3), old and new alternated; prints the best and the median of
# wall, and of user + system CPU (which a busy machine inflates less), and how far the new
# pictures are from the old (cloudcompare's largest relative RMSE over the pictures).
set -eu
old=$1 new=$2 runs=${3:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
cloudgen=$(dirname "$new")/../generator/cloudgen
cloudcompare=$(dirname "$new")/../tools/cloudcompare
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for cloud in cumulus_mediocris cumulus_humilis; do
    "$cloudgen" "$root/examples/$cloud.cloud" -o "$work/$cloud.vdb" >/dev/null
    cp "$root/examples/$cloud.render" "$work/"
done
awk 'tolower($1) == "resolution" { print "resolution 512x512"; next }
     tolower($1) == "pixel" && tolower($2) == "distance" { print "pixel distance", $3 / 2; next }
     { print }' "$root/examples/cumulus_mediocris.render" > "$work/mediocris512.render"
stat() { sort -n | awk '{ v[NR] = $1 } END { printf "best %.2f  median %.2f", v[1], v[int((NR + 1) / 2)] }'; }
worst() { # old new: the largest relative RMSE of new's EXR pictures against old's
    for f in "$1"/*.exr; do
        "$cloudcompare" "$2/$(basename "$f")" "$f" | awk '/relative RMSE RGB/ { print $4 }'
    done | sort -g | tail -1
}
for case in mediocris oct16; do
    for which in old new; do : > "$work/$which.wall"; : > "$work/$which.cpu"; done
    i=0
    while [ "$i" -lt "$runs" ]; do
        for which in old new; do
            eval bin=\$$which
            rm -rf "$work/$which.out"; mkdir -p "$work/$which.out"
            if [ "$case" = mediocris ]; then
                set -- "$work/mediocris512.render" -q -o "$work/$which.out/mediocris.exr"
            else
                set -- "$work/cumulus_humilis.render" --views oct:16 --view-size 128 -q --out-dir "$work/$which.out"
            fi
            /usr/bin/time -o "$work/t" -f "%e %U %S" "$bin" "$@"
            awk '{ print $1 }' "$work/t" >> "$work/$which.wall"
            awk '{ print $2 + $3 }' "$work/t" >> "$work/$which.cpu"
        done
        i=$((i + 1))
    done
    printf '%-10s wall  old: %s   new: %s\n' "$case" "$(stat < "$work/old.wall")" "$(stat < "$work/new.wall")"
    printf '%-10s CPU   old: %s   new: %s   new vs old: relative RMSE <= %s\n' "$case" \
        "$(stat < "$work/old.cpu")" "$(stat < "$work/new.cpu")" "$(worst "$work/old.out" "$work/new.out")"
done
