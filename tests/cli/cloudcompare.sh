#!/usr/bin/env bash
# cli.cloudcompare — the image comparison as the golden tests and users meet it: exit
# codes (0 within bounds, 1 a bound exceeded or bad input, 2 usage), the table on stdout,
# the exceeded bound named on stderr, --diff writing a picture and nothing on failure.
# Usage: cloudcompare.sh CLOUDCOMPARE MAKE_TEST_IMAGE [EXRMAKETILED]
set -u
tool=$1
make_image=$2
tiler=${3:-}
. "$(dirname "$0")/lib.sh"   # work, fail, expect, err_has, finish
out_has() { grep -qF -- "$1" "$work/out" || fail "stdout lacks '$1': $(head -c 400 "$work/out")"; }

"$make_image" "$work/a.exr" 32 24 gradient || fail "make a.exr"
"$make_image" "$work/a2.exr" 32 24 gradient || fail "make a2.exr"
"$make_image" "$work/b.exr" 32 24 gradient 0.01 || fail "make b.exr"
"$make_image" "$work/a.png" 32 24 gradient || fail "make a.png"
"$make_image" "$work/small.exr" 16 16 gradient || fail "make small.exr"
"$make_image" "$work/empty.exr" 32 24 empty || fail "make empty.exr"

# --help, --version, usage errors.
expect 0 "$tool" --help
grep -q '^Usage: cloudcompare' "$work/out" || fail "--help prints no usage on stdout"
expect 0 "$tool" --version
grep -q '^cloudcompare (cloudtools) [0-9]' "$work/out" || fail "--version output"
expect 2 "$tool"
err_has "wants two images"
expect 2 "$tool" "$work/a.exr"
expect 2 "$tool" "$work/a.exr" "$work/a.exr" "$work/a.exr"
err_has "too many arguments"
expect 2 "$tool" --no-such-option "$work/a.exr" "$work/a.exr"
expect 2 "$tool" --max-rmse abc "$work/a.exr" "$work/a.exr"
err_has "--max-rmse wants a number >= 0, not 'abc'"
expect 2 "$tool" --max-abs=-1 "$work/a.exr" "$work/a.exr"
expect 2 "$tool" --max-relative-rmse nan "$work/a.exr" "$work/a.exr"
expect 2 "$tool" --max-alpha-abs "$work/a.exr" "$work/a.exr"

# Identical images: RMSE 0, infinite PSNR, every bound met even at 0.
expect 0 "$tool" "$work/a.exr" "$work/a2.exr"
out_has "size                 32 x 24"
out_has "RMSE RGB             0"
out_has "PSNR RGB             inf dB"
out_has "max |diff| alpha     0"
grep -q '^covered pixels       [1-9][0-9]* (' "$work/out" || fail "covered pixels line"
[ -s "$work/err" ] && fail "a passing comparison wrote to stderr: $(cat "$work/err")"
expect 0 "$tool" --max-rmse 0 --max-relative-rmse 0 --max-abs 0 --max-alpha-abs 0 "$work/a.exr" "$work/a2.exr"

# An offset of 0.01 on every covered pixel: max |diff| 0.01 (in float), within or beyond bounds.
expect 0 "$tool" --max-abs 0.0101 --max-alpha-abs 0 "$work/b.exr" "$work/a.exr"
out_has "max |diff| RGB       0.01"
expect 1 "$tool" --max-abs 0.005 "$work/b.exr" "$work/a.exr"
err_has "cloudcompare: max |diff| RGB 0.01"
err_has "exceeds --max-abs 0.005"
out_has "RMSE RGB"
expect 1 "$tool" --max-rmse 0.001 --max-relative-rmse 0.5 "$work/b.exr" "$work/a.exr"
err_has "exceeds --max-rmse 0.001"
grep -q 'relative' "$work/err" && fail "a met bound was reported: $(cat "$work/err")"
expect 1 "$tool" --max-relative-rmse 0.001 "$work/b.exr" "$work/a.exr"
err_has "relative RMSE RGB"
expect 1 "$tool" --max-alpha-abs 0.5 "$work/empty.exr" "$work/a.exr"
err_has "max |diff| alpha 1 exceeds --max-alpha-abs 0.5"

# --quiet: nothing unless a bound fails, then only the failure.
expect 0 "$tool" --quiet --max-abs 1 "$work/b.exr" "$work/a.exr"
[ -s "$work/out" ] || [ -s "$work/err" ] && fail "--quiet printed something"
expect 1 "$tool" -q --max-abs 0.001 "$work/b.exr" "$work/a.exr"
[ -s "$work/out" ] && fail "--quiet printed the table"
err_has "exceeds --max-abs 0.001"

# EXR against the PNG of the same picture: the same size, differences from 8 bits after
# the tone curve, which are large where the radiance is high (about 0.2 at 2, 5 % overall).
expect 0 "$tool" --max-relative-rmse 0.1 --max-alpha-abs 0 "$work/a.png" "$work/a.exr"

# Unreadable or mismatched input: exit 1 with the diagnostic.
expect 1 "$tool" "$work/missing.exr" "$work/a.exr"
err_has "missing.exr: error: cannot open: No such file or directory"
echo "not an image" >"$work/text.exr"
expect 1 "$tool" "$work/a.exr" "$work/text.exr"
err_has "text.exr: error: not an OpenEXR or PNG image"
head -c 300 "$work/a.exr" >"$work/cut.exr"
expect 1 "$tool" "$work/cut.exr" "$work/a.exr"
err_has "cut.exr: error:"
expect 1 "$tool" "$work/small.exr" "$work/a.exr"
err_has "image sizes differ: test 16 x 16, reference 32 x 24"

# --diff: a picture of |test - reference| (EXR or PNG), written even when a bound fails.
expect 0 "$tool" --quiet --diff "$work/d.exr" "$work/b.exr" "$work/a.exr"
[ -s "$work/d.exr" ] || fail "--diff wrote no EXR"
"$make_image" "$work/zero.exr" 32 24 empty
expect 1 "$tool" --quiet --diff "$work/d.png" --max-abs 0 "$work/b.exr" "$work/a.exr"
[ -s "$work/d.png" ] || fail "--diff wrote no PNG when a bound failed"
# The EXR difference against black: its max |diff| is the offset, alpha 1 everywhere.
expect 0 "$tool" "$work/d.exr" "$work/zero.exr"
out_has "max |diff| RGB       0.01"
out_has "max |diff| alpha     1"
expect 1 "$tool" --diff "$work/d.tiff" "$work/b.exr" "$work/a.exr"
err_has "must end in .exr or .png"
[ -e "$work/d.tiff" ] && fail "an unknown --diff format made a file"
expect 1 "$tool" --diff "$work/no/such/d.exr" "$work/b.exr" "$work/a.exr"
err_has "cannot create"
echo "precious" >"$work/keep.exr"
expect 1 "$tool" --diff "$work/keep.exr" "$work/small.exr" "$work/a.exr"
[ "$(cat "$work/keep.exr")" = "precious" ] || fail "a failed run changed the existing --diff file"
ls "$work" | grep -q '\.tmp-' && fail "temporary files left behind"

# A tiled copy written by OpenEXR's own tool reads as the same image.
if [ -n "$tiler" ] && [ -x "$tiler" ]; then
    if "$tiler" -t 8 8 "$work/a.exr" "$work/tiled.exr" >/dev/null 2>&1; then
        expect 0 "$tool" --max-rmse 0 --max-alpha-abs 0 "$work/tiled.exr" "$work/a.exr"
    else
        fail "exrmaketiled could not tile a.exr"
    fi
fi

finish cli.cloudcompare
