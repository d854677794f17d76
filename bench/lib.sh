# lib.sh — sourced by bench/validate.sh and bench/validate_full.sh: their messages, the
# check of a positive integer option, and the release binaries they run.
# Before sourcing, set `me` (the script's name for messages), `root` (the checkout) and
# define usage().

die() { echo "$me: error: $*" >&2; exit 1; }

# positive_int OPTION VALUE : VALUE is an integer ≥ 1, or a message and the usage.
positive_int() {
    [[ $2 =~ ^[0-9]+$ ]] && [ "$((10#$2))" -ge 1 ] ||
        { echo "$me: $1 wants a positive integer, got '$2'" >&2; usage; }
}

# find_binaries : cloudgen, cloudrender and cloudcompare from build/release (CLOUDGEN,
# CLOUDRENDER, CLOUDCOMPARE override them), each checked to be there.
find_binaries() {
    local bin=$root/build/release/src b
    cloudgen=${CLOUDGEN:-$bin/generator/cloudgen}
    cloudrender=${CLOUDRENDER:-$bin/renderer/cloudrender}
    cloudcompare=${CLOUDCOMPARE:-$bin/tools/cloudcompare}
    for b in "$cloudgen" "$cloudrender" "$cloudcompare"; do
        [ -x "$b" ] || die "no executable $b (build it: cmake --preset release && cmake --build --preset release)"
    done
}
