#!/usr/bin/env bash
# cli.cloudgen — the command line as a user meets it: exit codes (0, 1 input, 2 usage),
# messages on stderr, no partial or damaged output after a failure.
# Usage: cloudgen.sh CLOUDGEN SOURCE_DIR
set -u
cloudgen=$1
src=$2
. "$(dirname "$0")/lib.sh"   # work, fail, expect, err_has, finish

expect 0 "$cloudgen" --help
grep -q '^Usage: cloudgen' "$work/out" || fail "--help prints no usage on stdout"
expect 0 "$cloudgen" --version
grep -q '^cloudgen (cloudtools) [0-9]' "$work/out" || fail "--version output"
expect 2 "$cloudgen"
err_has "missing the cloud description file"
expect 2 "$cloudgen" --no-such-option x.cloud
expect 2 "$cloudgen" --seed -3 "$src/examples/cumulus.cloud"
err_has "--seed wants an integer"
expect 2 "$cloudgen" --threads 0 "$src/examples/cumulus.cloud"
expect 2 "$cloudgen" a.cloud b.cloud
expect 1 "$cloudgen" "$work/missing.cloud"
err_has "missing.cloud: error: cannot open"

# A malformed description: a positioned message, and the existing output untouched.
printf 'cloud\nminimal coordinates <0,0,0>\nmaximal coordinates <9,9,9>\nellipsoid center <1,2,3> <4,4,4>\n' >"$work/bad.cloud"
echo "precious" >"$work/out.txt"
expect 1 "$cloudgen" "$work/bad.cloud" -o "$work/out.txt"
err_has "bad.cloud:4:26: error: expected 'semiaxis'"
[ "$(cat "$work/out.txt")" = "precious" ] || fail "a failed run changed the existing output file"
expect 1 "$cloudgen" "$work/bad.cloud" -o "$work/new.txt"
[ -e "$work/new.txt" ] && fail "a failed run created its output file"

# Semantic nonsense is refused with its place.
printf 'cloud\nminimal coordinates <0,0,0>\nmaximal coordinates <9,-1,9>\n' >"$work/minmax.cloud"
expect 1 "$cloudgen" "$work/minmax.cloud" -o "$work/new.txt"
err_has "minmax.cloud:3:"
[ -e "$work/new.txt" ] && fail "a refused description created its output file"

# An unwritable place: an error and no temporary file left behind.
mkdir "$work/ro" && chmod 555 "$work/ro"
if [ ! -w "$work/ro" ]; then
    expect 1 "$cloudgen" "$src/examples/cumulus.cloud" -o "$work/ro/out.txt"
    err_has "cannot create"
    [ -z "$(ls -A "$work/ro")" ] || fail "files left in the unwritable folder"
fi
expect 1 "$cloudgen" "$src/examples/cumulus.cloud" -o "$work/no/such/folder/out.txt"
# Writing to a full device fails loudly.
if [ -w /dev/full ]; then
    "$cloudgen" "$src/examples/cumulus.cloud" >/dev/full 2>"$work/err"
    [ $? -eq 1 ] || fail "writing to /dev/full did not fail"
    err_has "write error"
fi

# The same grid by -o, by stdout, from stdin, and with any thread count.
expect 0 "$cloudgen" "$src/examples/noisy_cumulus.cloud" -o "$work/a.txt"
[ -s "$work/err" ] && fail "a quiet run wrote to stderr: $(cat "$work/err")"
"$cloudgen" "$src/examples/noisy_cumulus.cloud" >"$work/b.txt" || fail "stdout run"
"$cloudgen" - <"$src/examples/noisy_cumulus.cloud" >"$work/c.txt" || fail "stdin run"
"$cloudgen" -j 1 "$src/examples/noisy_cumulus.cloud" -o "$work/d.txt" || fail "1 thread"
"$cloudgen" --threads=3 "$src/examples/noisy_cumulus.cloud" -o "$work/e.txt" || fail "3 threads"
for f in b c d e; do
    cmp -s "$work/a.txt" "$work/$f.txt" || fail "output $f differs from -o output"
done
[ "$(head -3 "$work/a.txt" | tr '\n' ' ')" = "80 64 80 " ] || fail "dimensions line: $(head -3 "$work/a.txt")"
[ "$(wc -l <"$work/a.txt")" -eq $((3 + 80 * 64 * 80)) ] || fail "value count"
ls "$work" | grep -q '\.tmp-' && fail "temporary files left behind"

# --seed overrides the file's seed.
"$cloudgen" --seed 99 "$src/examples/noisy_cumulus.cloud" -o "$work/s.txt" || fail "--seed run"
cmp -s "$work/a.txt" "$work/s.txt" && fail "--seed did not change the noise"

# --summary describes the grid on stderr.
expect 0 "$cloudgen" --summary "$src/examples/cumulus.cloud" -o "$work/sum.txt"
err_has "120 x 60 x 60 grid (432000 voxels), 5 ellipsoids"
err_has "occupied:"

finish cli.cloudgen
