#!/usr/bin/env bash
# cli.cloudrender — the command line as a user meets it: exit codes (0, 1 input, 2 usage),
# messages on stderr, where the pictures land, no partial or damaged output after a
# failure, and images that do not depend on the thread count.
# Usage: cloudrender.sh CLOUDRENDER CLOUDGEN SOURCE_DIR
# Works on a 16³ grid rendered at 32x32, so the whole script takes a few seconds.
set -u
cloudrender=$1
cloudgen=$2
src=$3
. "$(dirname "$0")/lib.sh"   # work, fail, expect, err_has, finish
quiet_run() { # quiet_run WHAT : the last run printed nothing at all
    [ -s "$work/out" ] && fail "$1: wrote to stdout: $(head -c 200 "$work/out")"
    [ -s "$work/err" ] && fail "$1: wrote to stderr: $(head -c 200 "$work/err")"
}
is_exr() { [ "$(head -c 4 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "762f3101" ]; }
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }

# --- Inputs: a 16³ cloud, its grid, and a 32x32 view of it. -----------------------------
cat >"$work/tiny.cloud" <<'EOF'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <15, 15, 15>
ellipsoid center <8, 8, 8> semiaxis <6, 5, 6> center density 0.9 border density 0.1
ellipsoid center <6, 10, 7> semiaxis <4, 4, 4> center density 1.0
EOF
"$cloudgen" "$work/tiny.cloud" -o "$work/tiny.txt" || { echo "FAIL: cloudgen cannot make the test grid" >&2; exit 1; }
# Line numbers matter: the messages below name line:col of this file's items.
cat >"$work/base.render" <<'EOF'
render parameters
cloud tiny.txt <0, 0, 0>
observer <0, 0, -60>
view direction <0, 0, 1>
light vector <1, -2, 1>
picture plane distance 1.0
pixel distance 0.01
resolution 32x32
EOF
# variant NAME SED-SCRIPT : $work/NAME.render, the base file edited by SED-SCRIPT
variant() { sed -e "$2" "$work/base.render" >"$work/$1.render"; }
mkdir "$work/cwd" "$work/sub"   # cwd: an empty current folder; sub: a second folder
cp "$work/tiny.txt" "$work/sub/tiny.txt"

# --- --help, --version ------------------------------------------------------------------
expect 0 "$cloudrender" --help
grep -q '^Usage: cloudrender' "$work/out" || fail "--help prints no usage on stdout"
[ -s "$work/err" ] && fail "--help wrote to stderr"
cp "$work/out" "$work/help.txt"
expect 0 "$cloudrender" -h
cmp -s "$work/out" "$work/help.txt" || fail "-h differs from --help"
expect 0 "$cloudrender" --version
grep -q '^cloudrender (cloudtools) [0-9]' "$work/out" || fail "--version output: $(cat "$work/out")"
expect 0 "$cloudrender" -V
grep -q '^cloudrender (cloudtools) [0-9]' "$work/out" || fail "-V output"

# Every option that --help lists is accepted, long (both spellings) and short.
value_for() { # a valid value for an option's argument
    case $1 in
        output) echo "$work/opt.exr" ;;
        method) echo nishita ;;
        order) echo 2 ;;
        pattern-size) echo 5 ;;
        exposure) echo 1.5 ;;
        threads) echo 2 ;;
        spp) echo 3 ;;
        seed) echo 7 ;;
        photons) echo 20000 ;;
        error-image) echo "$work/opt-error.exr" ;;
        views) echo 2 ;;
        out-dir) echo "$work/optset" ;;
        ground) echo -5 ;;
        view-size) echo 8 ;;
        pixel-samples) echo 4 ;;
        background) echo black ;;
        *) return 1 ;;
    esac
}
listed=0
while IFS= read -r line; do
    [[ $line =~ ^\ \ (-([[:alnum:]]),\ )?\ *--([a-z][a-z-]*)(=[A-Z]+)? ]] || continue
    short=${BASH_REMATCH[2]} long=${BASH_REMATCH[3]} arg=${BASH_REMATCH[4]}
    listed=$((listed + 1))
    forms=()
    if [ -n "$arg" ]; then
        value=$(value_for "$long") || { fail "--help lists --$long$arg, this test has no value for it"; continue; }
        forms+=("--$long=$value" "--$long $value")
        [ -n "$short" ] && forms+=("-$short $value")
    else
        forms+=("--$long")
        [ -n "$short" ] && forms+=("-$short")
    fi
    for form in "${forms[@]}"; do
        rm -f "$work/opt.exr"
        # shellcheck disable=SC2086  # the form is one or two words on purpose
        extra=()
        case $long in
            spp | seed | order-images | error-image) extra=(--method pathtrace --spp 2) ;;
            photons) extra=(--method full) ;;
            views) extra=(--out-dir "$work/optset") ;;
            out-dir) extra=(--views 2) ;;
            above | ground) extra=(--views 2 --out-dir "$work/optset") ;;
            view-size) extra=(--views oct:2 --out-dir "$work/optset") ;;
        esac
        rm -rf "$work/optset"
        case $long in
            help | version) expect 0 "$cloudrender" $form ;;
            output) expect 0 "$cloudrender" $form "$work/base.render" ;;
            views | out-dir | above | ground | view-size) expect 0 "$cloudrender" "${extra[@]}" $form "$work/base.render" ;;
            *) expect 0 "$cloudrender" "${extra[@]}" $form "$work/base.render" -o "$work/opt.exr" ;;
        esac
        case $long in
            help | version) [ -s "$work/out" ] || fail "'$form' printed nothing" ;;
            views | out-dir | above | ground | view-size) [ -s "$work/optset/base.views" ] || fail "'$form' wrote no view set" ;;
            *) is_exr "$work/opt.exr" || fail "'$form' wrote no EXR image" ;;
        esac
    done
done <"$work/help.txt"
[ "$listed" -ge 10 ] || fail "found only $listed options in --help (the parse of its table broke?)"

# --- Usage errors: exit 2, nothing written. ---------------------------------------------
(   # in a subshell, so the runs happen in an empty current folder
    failures=0
    cd "$work/cwd" || exit 1
    expect 2 "$cloudrender"
    err_has "missing the render parameter file"
    err_has "Try 'cloudrender --help'"
    expect 2 "$cloudrender" "$work/base.render" "$work/base.render"
    err_has "more than one parameter file given"
    expect 2 "$cloudrender" --no-such-option "$work/base.render"
    for bad in 0 4 x 1.5 ""; do
        expect 2 "$cloudrender" --order "$bad" "$work/base.render"
    done
    err_has "--order wants"
    expect 2 "$cloudrender" --order 4 "$work/base.render"
    err_has "--order wants 1 to 3 for method nishita"
    for opt in "--spp 4" "--order-images" "--error-image $work/e.exr"; do
        # shellcheck disable=SC2086
        expect 2 "$cloudrender" $opt "$work/base.render"
        err_has "are for method pathtrace"
    done
    expect 2 "$cloudrender" --seed 3 "$work/base.render"
    err_has "--seed is for methods pathtrace and full"
    expect 2 "$cloudrender" --photons 1000 "$work/base.render"
    err_has "--photons is for method full"
    expect 2 "$cloudrender" --method full --spp 4 "$work/base.render"
    for bad in 0 -1 x 1.5 1e6 1000000000001 ""; do
        expect 2 "$cloudrender" --method full --photons "$bad" "$work/base.render"
    done
    err_has "--photons wants an integer from 1 to 1000000000000"
    expect 2 "$cloudrender" --method pathtrace --spp 0 "$work/base.render"
    expect 2 "$cloudrender" --method pathtrace --seed -1 "$work/base.render"
    expect 2 "$cloudrender" --method pathtrace --error-image "$work/e.tif" "$work/base.render"
    for bad in 4 10 0 -3 y; do
        expect 2 "$cloudrender" --pattern-size "$bad" "$work/base.render"
    done
    expect 2 "$cloudrender" --pattern-size 4 "$work/base.render"
    err_has "--pattern-size wants an odd number"
    for bad in x 1e400 nan 65 -65 "2 stops" ""; do
        expect 2 "$cloudrender" --exposure "$bad" "$work/base.render"
    done
    err_has "--exposure wants a number of stops"
    for bad in 0 -1 x 1.5 1025; do
        expect 2 "$cloudrender" --threads "$bad" "$work/base.render"
    done
    err_has "--threads wants an integer"
    for bad in pic.txt pic.jpg pic pic.exr.gz pic.; do
        expect 2 "$cloudrender" "$work/base.render" -o "$work/$bad"
        [ -e "$work/$bad" ] && fail "-o $bad created a file"
    done
    err_has "the output name must end in .exr or .png"
    for bad in Full Nishita2 PathTrace fast ""; do
        expect 2 "$cloudrender" --method "$bad" "$work/base.render"
    done
    err_has "unknown method"
    [ -z "$(ls -A .)" ] || fail "usage errors left files in the current folder: $(ls -A .)"
    exit "$failures"
)
failures=$((failures + $?))   # the subshell exits with its own failure count

# --- Input errors: exit 1, a precise message, no output created, none damaged. ----------
# refuse PARAMS MESSAGE [MESSAGE...] : three runs of cloudrender PARAMS that must fail with
# each MESSAGE on stderr: with -o to a new file (not created), with -o to an existing file
# (left as it was), and without -o from an empty current folder (nothing appears there).
refuse() {
    local params=$1 m; shift
    rm -f "$work/new.exr" "$work/new.png"
    expect 1 "$cloudrender" --quiet "$params" -o "$work/new.exr"
    for m in "$@"; do err_has "$m"; done
    [ -e "$work/new.exr" ] && fail "$params: a failed run created its output file"
    echo "precious" >"$work/keep.png"
    expect 1 "$cloudrender" "$params" -o "$work/keep.png"
    for m in "$@"; do err_has "$m"; done
    [ "$(cat "$work/keep.png")" = "precious" ] || fail "$params: a failed run changed the existing output file"
    (cd "$work/cwd" && "$cloudrender" "$params" >/dev/null 2>&1)
    [ $? -eq 1 ] || fail "$params: wrong exit code without -o"
    [ -z "$(ls -A "$work/cwd")" ] && return
    fail "$params: a failed run without -o left files: $(ls -A "$work/cwd")"
    rm -f "$work/cwd"/*
}

refuse "$work/no-such.render" "$work/no-such.render: error: cannot open"

printf 'render parameters\ncloud tiny.txt <0,0,0>\nobserver <0,0>\n' >"$work/malformed.render"
refuse "$work/malformed.render" "$work/malformed.render:3:14: error: expected ','"

# The data file is resolved against the parameter file's folder, and the message says so.
variant nodata 's/^cloud tiny.txt/cloud missing.txt/'
mv "$work/nodata.render" "$work/sub/nodata.render"
refuse "$work/sub/nodata.render" "$work/sub/missing.txt: error: cannot open"

printf '2\n2\n2\n0.1\n0.2\nabc\n0\n0\n0\n0\n0\n' >"$work/letters.txt"
variant letters 's/^cloud tiny.txt/cloud letters.txt/'
refuse "$work/letters.render" "$work/letters.txt:6:1: error: expected a density value, found 'abc'"

printf '2\n2\n2\n0\n0\n0\n0\n0\n0\n0\n1.5\n' >"$work/range.txt"
variant range 's/^cloud tiny.txt/cloud range.txt/'
refuse "$work/range.render" "$work/range.txt:11:1: error: density must lie in [0,1]"

# Header counts that do not match the values: too few (two ways to notice), too many.
printf '2\n2\n2\n0.100000\n0.200000\n0.300000\n' >"$work/short.txt"
variant short 's/^cloud tiny.txt/cloud short.txt/'
refuse "$work/short.render" "$work/short.txt:6: error:" "of the 2 x 2 x 2 = 8 values"
printf '4\n4\n4\n0.5\n0.5\n' >"$work/tiny-body.txt"
variant tinybody 's/^cloud tiny.txt/cloud tiny-body.txt/'
refuse "$work/tinybody.render" "$work/tiny-body.txt:3: error: header promises 4 x 4 x 4 = 64 values"
printf '2\n2\n2\n0\n0\n0\n0\n0\n0\n0\n0\n0.5\n' >"$work/long.txt"
variant long 's/^cloud tiny.txt/cloud long.txt/'
refuse "$work/long.render" "$work/long.txt:12:1: error: expected end of file after the last value"

variant view 's/^view direction .*/view direction <0, 0, 0>/'
refuse "$work/view.render" "$work/view.render:4:16: error: the view direction must not be zero"
variant light 's/^light vector .*/light vector <0, 0, 0>/'
refuse "$work/light.render" "$work/light.render:5:14: error: the light vector must not be zero"
variant plane0 's/^picture plane distance .*/picture plane distance 0/'
refuse "$work/plane0.render" "$work/plane0.render:6:24: error: picture plane distance must be between 1e-9 and 1e9, not 0"
variant planeneg 's/^picture plane distance .*/picture plane distance -1.5/'
refuse "$work/planeneg.render" "$work/planeneg.render:6:24: error: picture plane distance must be between 1e-9 and 1e9, not -1.5"
variant pixel0 's/^pixel distance .*/pixel distance 0/'
refuse "$work/pixel0.render" "$work/pixel0.render:7:16: error: pixel distance must be between 1e-9 and 1e9, not 0"
variant res0 's/^resolution .*/resolution 0x10/'
refuse "$work/res0.render" "$work/res0.render:8:12: error: resolution width must be between 1 and 16384, not 0"
variant reshuge 's/^resolution .*/resolution 100000x100000/'
refuse "$work/reshuge.render" "$work/reshuge.render:8:12: error: resolution width must be between 1 and 16384, not 100000"

# The method named in the file is used; the one the grammar knows but this version does
# not compute is refused.
variant pathtrace '$a method pathtrace\nsamples 4\norder 0'
expect 0 "$cloudrender" --quiet "$work/pathtrace.render" -o "$work/pt.exr" --order-images --error-image "$work/pt-error.png"
for f in pt.exr pt.order1.exr pt.order2.exr pt.order3.exr pt.order4plus.exr pt-error.png; do
    [ -s "$work/$f" ] || fail "method pathtrace with --order-images and --error-image did not write $f"
done
expect 0 "$cloudrender" "$work/pathtrace.render" -o "$work/pt2.exr"
err_has "relative standard error"
cmp -s "$work/pt.exr" "$work/pt2.exr" || fail "pathtrace with the same seed gave a different image"
expect 0 "$cloudrender" --quiet --seed 9 "$work/pathtrace.render" -o "$work/pt3.exr"
cmp -s "$work/pt.exr" "$work/pt3.exr" && fail "--seed did not change the pathtrace image"
expect 0 "$cloudrender" --quiet --threads 1 "$work/pathtrace.render" -o "$work/pt4.exr"
cmp -s "$work/pt.exr" "$work/pt4.exr" || fail "pathtrace with one thread gave a different image"
# Method full: every order by default (order 0), or the order asked for; the same image
# for a seed and any thread count up to float rounding; --seed changes it; order 1 is
# nishita's order 1 exactly.
variant full '$a method full\nphotons 50000'
expect 0 "$cloudrender" --quiet "$work/full.render" -o "$work/full.exr" --stats
err_has "full, order 0 (all)"
err_has "light traced: 50000 photons from the sun, 0 from the sky"
expect 0 "$cloudrender" --quiet "$work/full.render" -o "$work/full2.exr"
cmp -s "$work/full.exr" "$work/full2.exr" || fail "method full with the same seed gave a different image"
expect 0 "$cloudrender" --quiet --seed 5 "$work/full.render" -o "$work/full3.exr"
cmp -s "$work/full.exr" "$work/full3.exr" && fail "--seed did not change the method full image"
expect 0 "$cloudrender" --quiet --photons 80000 "$work/full.render" -o "$work/full4.exr" --stats
err_has "light traced: 80000 photons"
expect 0 "$cloudrender" --quiet --method full --order 1 "$work/base.render" -o "$work/full1.exr"
expect 0 "$cloudrender" --quiet --order 1 "$work/base.render" -o "$work/nishita1.exr"
cmp -s "$work/full1.exr" "$work/nishita1.exr" || fail "method full at order 1 differs from nishita's order 1"
variant fullsky '$a method full\nphotons 50000\nsky preetham turbidity 3'
expect 0 "$cloudrender" --quiet "$work/fullsky.render" -o "$work/fullsky.exr" --stats
err_has "from the sky"
# --background sky: the picture over the sky it was lit by (values: test_render); black is
# the default; refused without a sky (exit 1) and for view sets (exit 2), writing nothing.
expect 0 "$cloudrender" --quiet --background black "$work/fullsky.render" -o "$work/fullsky_black.exr"
cmp -s "$work/fullsky.exr" "$work/fullsky_black.exr" || fail "--background black changed the picture"
expect 0 "$cloudrender" --quiet --background sky "$work/fullsky.render" -o "$work/fullsky_over.exr"
is_exr "$work/fullsky_over.exr" || fail "--background sky wrote no EXR"
cmp -s "$work/fullsky.exr" "$work/fullsky_over.exr" && fail "--background sky changed nothing"
expect 1 "$cloudrender" --background sky "$work/base.render" -o "$work/nosky.exr"
err_has "$work/base.render: error: --background sky puts the picture over the sky it was lit by"
[ -e "$work/nosky.exr" ] && fail "a refused --background sky wrote a picture"
expect 2 "$cloudrender" --background sky --views 2 --out-dir "$work/skyset" "$work/fullsky.render"
err_has "no --background sky"
[ -e "$work/skyset" ] && fail "a refused --background sky made a view set folder"
# The same said in the file; the command line wins; a view set from that file is the cloud
# alone, as every view set (the file's background is for its one picture).
variant fullsky_file '$a method full\nphotons 50000\nsky preetham turbidity 3\nbackground sky'
expect 0 "$cloudrender" --quiet "$work/fullsky_file.render" -o "$work/fullsky_file.exr"
cmp -s "$work/fullsky_over.exr" "$work/fullsky_file.exr" || fail "the file's 'background sky' differs from --background sky"
expect 0 "$cloudrender" --quiet --background black "$work/fullsky_file.render" -o "$work/fullsky_file_black.exr"
cmp -s "$work/fullsky.exr" "$work/fullsky_file_black.exr" || fail "--background black did not win over the file's 'background sky'"
expect 0 "$cloudrender" --quiet --views 2 --out-dir "$work/fileset" "$work/fullsky_file.render"
[ -s "$work/fileset/fullsky_file.views" ] || fail "a file with 'background sky' made no view set"
# pixel samples in the file, as --pixel-samples
variant px4 '$a pixel samples 4'
expect 0 "$cloudrender" --quiet "$work/px4.render" -o "$work/px4.exr"
expect 0 "$cloudrender" --quiet --pixel-samples 4 "$work/base.render" -o "$work/px4_cli.exr"
cmp -s "$work/px4.exr" "$work/px4_cli.exr" || fail "'pixel samples 4' in the file differs from --pixel-samples 4"
expect 0 "$cloudrender" --quiet "$work/base.render" -o "$work/px1.exr"
cmp -s "$work/px4.exr" "$work/px1.exr" && fail "'pixel samples 4' changed nothing"
expect 2 "$cloudrender" --background blue "$work/base.render" -o "$work/blue.exr"
err_has "--background wants 'black' or 'sky', not 'blue'"
[ -e "$work/blue.exr" ] && fail "a refused --background wrote a picture"
# Orders nishita cannot compute; the command line wins over the file.
variant order0 '$a order 0'
refuse "$work/order0.render" "$work/order0.render: error: method nishita computes orders 1 to 3; the file asks for 0"
variant order5 '$a order 5'
expect 0 "$cloudrender" --order 2 "$work/order5.render" -o "$work/order5.exr"
is_exr "$work/order5.exr" || fail "--order 2 did not override the file's 'order 5'"
# An output name in the file must have a known extension too (only checked without -o,
# which wins over it).
variant badout '$a output picture.tif'
(cd "$work/cwd" && "$cloudrender" "$work/badout.render" >"$work/out" 2>"$work/err")
[ $? -eq 1 ] || fail "'output picture.tif' in the file was not refused with exit 1"
err_has "$work/badout.render: error: the output name must end in .exr or .png: '$work/picture.tif'"
[ -e "$work/picture.tif" ] && fail "a refused 'output' name was created"
[ -z "$(ls -A "$work/cwd")" ] || fail "a refused 'output' name left files: $(ls -A "$work/cwd")"

# An unwritable place: an error, no output and no temporary file left behind.
mkdir "$work/ro" && chmod 555 "$work/ro"
if [ ! -w "$work/ro" ]; then
    expect 1 "$cloudrender" "$work/base.render" -o "$work/ro/out.exr"
    [ -s "$work/err" ] || fail "a write to an unwritable folder failed silently"
    [ -z "$(ls -A "$work/ro")" ] || fail "files left in the unwritable folder: $(ls -A "$work/ro")"
fi
chmod 755 "$work/ro"
expect 1 "$cloudrender" "$work/base.render" -o "$work/no/such/folder/out.exr"

# --- Renders that must work. ------------------------------------------------------------
# The observer inside the cloud: the view from within renders.
variant inside 's/^observer .*/observer <0, 0, 0>/'
expect 0 "$cloudrender" "$work/inside.render" -o "$work/inside.exr"
is_exr "$work/inside.exr" || fail "an observer inside the cloud rendered no image"

# Default naming: no -o, no `output`: NAME.exr and NAME.png in the current folder.
cp "$work/base.render" "$work/sub/scene.render"
(cd "$work/cwd" && "$cloudrender" "$work/sub/scene.render" >"$work/out" 2>"$work/err")
[ $? -eq 0 ] || fail "default naming run: $(head -c 300 "$work/err")"
is_exr "$work/cwd/scene.exr" || fail "no scene.exr in the current folder"
is_png "$work/cwd/scene.png" || fail "no scene.png in the current folder"
[ -e "$work/sub/scene.exr" ] && fail "the default output went beside the parameter file, not to the current folder"
[ "$(ls -A "$work/cwd" | tr '\n' ' ')" = "scene.exr scene.png " ] || fail "default naming wrote: $(ls -A "$work/cwd")"
rm -f "$work/cwd"/*

# `output` in the file: relative to the parameter file's folder; -o wins over it.
sed '$a output framed.png' "$work/base.render" >"$work/sub/framed.render"
(cd "$work/cwd" && "$cloudrender" "$work/sub/framed.render" 2>"$work/err")
[ $? -eq 0 ] || fail "'output' run: $(head -c 300 "$work/err")"
is_png "$work/sub/framed.png" || fail "'output framed.png' did not land beside the parameter file"
[ -z "$(ls -A "$work/cwd")" ] || fail "'output' in the file also wrote into the current folder: $(ls -A "$work/cwd")"
rm -f "$work/sub/framed.png"
(cd "$work/cwd" && "$cloudrender" "$work/sub/framed.render" -o wins.exr 2>"$work/err")
[ $? -eq 0 ] || fail "-o over 'output' run: $(head -c 300 "$work/err")"
is_exr "$work/cwd/wins.exr" || fail "-o did not win over the file's 'output'"
[ -e "$work/sub/framed.png" ] && fail "the file's 'output' was written although -o was given"
rm -f "$work/cwd"/*

# The reference picture for the comparisons below.
expect 0 "$cloudrender" "$work/base.render" -o "$work/ref.exr"
quiet_run "a run with stderr not a terminal"
is_exr "$work/ref.exr" || fail "no EXR from -o ref.exr"

# `-`: the parameter file from standard input, its data file relative to the current folder.
(cd "$work" && "$cloudrender" - -o "$work/stdin.exr" <"$work/base.render" 2>"$work/err")
[ $? -eq 0 ] || fail "stdin run: $(head -c 300 "$work/err")"
cmp -s "$work/ref.exr" "$work/stdin.exr" || fail "the image from stdin differs from the one from the file"
(cd "$work/cwd" && "$cloudrender" - -o "$work/stdin2.exr" <"$work/base.render" 2>"$work/err")
[ $? -eq 1 ] || fail "stdin run in a folder without tiny.txt did not fail"
grep -q "tiny.txt: error: cannot open" "$work/err" || fail "stdin: data file not taken relative to the current folder: $(head -c 300 "$work/err")"
[ -e "$work/stdin2.exr" ] && fail "a failed stdin run created its output"
[ -z "$(ls -A "$work/cwd")" ] || fail "a failed stdin run left files: $(ls -A "$work/cwd")"

# --stats: the table on stderr, nothing on stdout.
expect 0 "$cloudrender" --stats "$work/base.render" -o "$work/stats.exr"
[ -s "$work/out" ] && fail "--stats wrote to stdout"
for row in 'reference pattern' 'sunlight (absorption)' 'scattered intensities' 'image (ray casting)' 'renderer total'; do
    grep -qE "^$(printf '%s' "$row" | sed 's/[][().*]/\\&/g') +[0-9.]+ s +[0-9.]+ MB" "$work/err" ||
        fail "--stats lacks the row '$row'"
done
err_has "16 x 16 x 16 voxels, 32 x 32 pixels, order 3"
cmp -s "$work/ref.exr" "$work/stats.exr" || fail "--stats changed the image"

# --quiet prints nothing; without it the progress bar goes only to a terminal.
expect 0 "$cloudrender" --quiet "$work/base.render" -o "$work/quiet.exr"
quiet_run "--quiet"
cmp -s "$work/ref.exr" "$work/quiet.exr" || fail "--quiet changed the image"
if command -v script >/dev/null 2>&1 && script -qec true /dev/null >/dev/null 2>&1; then
    script -qec "'$cloudrender' '$work/base.render' -o '$work/tty.exr'" /dev/null >"$work/tty.out" 2>&1
    grep -q 'ray casting' "$work/tty.out" || fail "no progress bar on a terminal"
    script -qec "'$cloudrender' --quiet '$work/base.render' -o '$work/tty.exr'" /dev/null >"$work/tty.out" 2>&1
    [ -s "$work/tty.out" ] && fail "--quiet printed on a terminal: $(head -c 200 "$work/tty.out")"
fi

# The image does not depend on the thread count.
expect 0 "$cloudrender" --threads 1 "$work/base.render" -o "$work/t1.exr"
expect 0 "$cloudrender" --threads=3 "$work/base.render" -o "$work/t3.exr"
cmp -s "$work/t1.exr" "$work/t3.exr" || fail "--threads 1 and --threads 3 give different images"
cmp -s "$work/t1.exr" "$work/ref.exr" || fail "--threads 1 and the default thread count give different images"

# The scattering order matters: single scattering is darker than three orders.
expect 0 "$cloudrender" --order 1 "$work/base.render" -o "$work/o1.exr"
cmp -s "$work/o1.exr" "$work/ref.exr" && fail "--order 1 gives the same image as --order 3"
expect 0 "$cloudrender" --order 3 "$work/base.render" -o "$work/o3.exr"
cmp -s "$work/o3.exr" "$work/ref.exr" || fail "--order 3 differs from the default order"

# Exposure tone-maps the PNG only; the EXR keeps linear radiance.
expect 0 "$cloudrender" "$work/base.render" -o "$work/e0.png"
expect 0 "$cloudrender" --exposure 2 "$work/base.render" -o "$work/e2.png"
expect 0 "$cloudrender" --exposure 2 "$work/base.render" -o "$work/e2.exr"
is_png "$work/e0.png" || fail "-o e0.png wrote no PNG"
cmp -s "$work/e0.png" "$work/e2.png" && fail "--exposure 2 did not change the PNG"
cmp -s "$work/e2.exr" "$work/ref.exr" || fail "--exposure changed the EXR"
# Upper-case extensions are recognised.
expect 0 "$cloudrender" "$work/base.render" -o "$work/upper.EXR"
cmp -s "$work/upper.EXR" "$work/ref.exr" || fail "-o upper.EXR is not the same EXR"

# No temporary files anywhere, after all those failures and successes.
leftovers=$(find "$work" -name '*.tmp-*')
[ -z "$leftovers" ] || fail "temporary files left behind: $leftovers"

finish cli.cloudrender
