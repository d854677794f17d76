#!/bin/sh
# back_to_back.sh — the same renders with two builds of cloudrender, alternated, so that a
# refactoring can be shown to keep its speed (issue 13: within 5 %) on a busy machine.
#
#   bench/back_to_back.sh OLD/cloudrender NEW/cloudrender [RUNS]
#
# Renders bench/ten_ellipsoids.cloud (100³, made with NEW's cloudgen) at 256² with
# nishita order 1 (the sun tracer), nishita order 3 and full, RUNS times each (default 5),
# alternating old and new, and prints the best and the median of the user CPU seconds of
# each, and whether the two pictures are the same bytes.
set -eu
old=$1 new=$2 runs=${3:-5}
here=$(cd "$(dirname "$0")" && pwd)
cloudgen=$(dirname "$new")/../generator/cloudgen
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cloudgen" "$here/ten_ellipsoids.cloud" -o "$work/bench.txt" -q 2>/dev/null || "$cloudgen" "$here/ten_ellipsoids.cloud" -o "$work/bench.txt"
cat > "$work/bench.render" <<'END'
render parameters
cloud bench.txt <0, 0, 0>
observer <0, 20, -260>
view direction <0, -0.07, 1>
light vector <1, -2, 1>
picture plane distance 1.0
pixel distance 0.0021
resolution 256x256
END
stat() { sort -n | awk '{ v[NR] = $1 } END { printf "best %.3f  median %.3f", v[1], v[int((NR + 1) / 2)] }'; }
for case in "nishita 1" "nishita 3" "full 0"; do
    set -- $case
    : > "$work/old.t"; : > "$work/new.t"
    i=0
    while [ $i -lt "$runs" ]; do
        for which in old new; do
            eval bin=\$$which
            /usr/bin/time -a -o "$work/$which.t" -f %U "$bin" "$work/bench.render" -m "$1" -n "$2" -j 1 -q \
                -o "$work/$which.exr" 2>/dev/null
        done
        i=$((i + 1))
    done
    same=different; cmp -s "$work/old.exr" "$work/new.exr" && same=identical
    printf '%-10s order %s  old: %s   new: %s   pictures %s\n' "$1" "$2" \
        "$(stat < "$work/old.t")" "$(stat < "$work/new.t")" "$same"
done
