#!/usr/bin/env bash
# cli.hardening — the inputs of issue 12, tried as a hostile user would: values that parse
# but overflow, special files as inputs and outputs, signals, a folder of someone else's
# files as --out-dir, a picture whose header lies, files from someone else. Each must give
# exit 1 or 2 with a positioned message, no hang, no changed file and nothing left behind.
# (docs/internals.md, "Hardening" holds the rules these check.)
# Usage: hardening.sh CLOUDGEN CLOUDRENDER CLOUDSCENE CLOUDCOMPARE SOURCE_DIR
set -u
cloudgen=$1
cloudrender=$2
cloudscene=$3
cloudcompare=$4
src=$5
. "$(dirname "$0")/lib.sh"   # work, fail, expect, err_has, finish
# quick CODE CMD...: like expect, and the command must end within 20 s
quick() {
    local want=$1; shift
    timeout 20 "$@" >"$work/out" 2>"$work/err"
    local got=$?
    [ "$got" -eq 124 ] && { fail "hangs: $*"; return; }
    [ "$got" -eq "$want" ] || fail "exit $got, wanted $want: $*  ($(head -c 300 "$work/err"))"
}
err_lacks() { grep -qF -- "$1" "$work/err" && fail "stderr shows '$1': $(head -c 300 "$work/err")"; }
no_temporaries() {
    local left
    left=$(find "$1" -name '*.tmp-*' 2>/dev/null)
    [ -z "$left" ] || fail "$2 left temporaries: $left"
}

cd "$work" || exit 1
cat >tiny.cloud <<'EOF'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <15, 15, 15>
ellipsoid center <8, 8, 8> semiaxis <6, 5, 6> center density 0.9 border density 0.1
EOF
"$cloudgen" tiny.cloud -o tiny.txt || { echo "FAIL: cloudgen cannot make the test grid" >&2; exit 1; }
cat >base.render <<'EOF'
render parameters
cloud tiny.txt <0, 30, 0>
observer <0, 30, -60>
view direction <0, 0, 1>
light vector <1, -2, 1>
picture plane distance 1.0
pixel distance 0.02
resolution 16x16
EOF
variant() { sed -e "$2" base.render >"$1.render"; }
"$cloudrender" base.render --views 2 --out-dir set --quiet || { echo "FAIL: no view set" >&2; exit 1; }
cat >base.scene <<'EOF'
scene
terrain size 16 spacing 16 height 25 seed 1
sun <1, -2, 1>
window 64x36
observer <100, 90, 20> heading 10 pitch 12
cloud set/base.views position <120, 200, 120>
EOF

# --- 1. cloudscene: values that parse but overflow, NaN cameras --------------------------
sed 's/spacing 16/spacing 1e39/' base.scene >overflow.scene
quick 1 "$cloudscene" overflow.scene --headless -o f.png
err_has "overflow.scene:2:25: error: terrain spacing must be between 1e-9 and 1e9, not 1e39"
sed 's/position <120, 200, 120>/position <1e300, 200, 120>/' base.scene >far.scene
quick 1 "$cloudscene" far.scene --headless -o f.png
err_has "far.scene:6:32: error: the cloud position must lie within"
for camera in nan,0,10,0,0 0,0,nan,0,0 0,0,10,0,nan 0,0,10,inf,0 1e300,0,10,0,0 0,0,-1,0,0 0,0,10,0,90; do
    quick 2 "$cloudscene" base.scene --headless -o f.png --camera "$camera"
    err_has "--camera wants"
done
printf '100 20 10 0 0\nnan 0 10 0 0\n' >nan.path
quick 1 "$cloudscene" base.scene --headless -o 'f%d.png' --path nan.path
err_has "nan.path:2:1: error: expected 'X Z EYE HEADING PITCH': five finite numbers"
[ -e f0.png ] && fail "a path with a bad line drew frames before it"
printf '100 20 nan 0 0\n' >eye.path
quick 1 "$cloudscene" base.scene --headless -o 'f%d.png' --path eye.path
err_has "eye.path:1:8: error:"
printf '100 20 10 0 1e999\n' >pitch.path
quick 1 "$cloudscene" base.scene --headless -o 'f%d.png' --path pitch.path
err_has "pitch.path:1:"
printf '100 20 10 0 95\n' >steep.path
quick 1 "$cloudscene" base.scene --headless -o 'f%d.png' --path steep.path
err_has "steep.path:1:1: error: the pitch must be between -89 and 89 degrees"
quick 2 "$cloudscene" base.scene --headless -o f.png --keys 'up:99999999999999999999'
quick 2 "$cloudscene" base.scene --headless -o f.png --step nan
quick 2 "$cloudscene" base.scene --headless -o f.png --size 16384x16384   # 268 Mpx: beyond the cap
err_has "--size wants WIDTHxHEIGHT"
sed 's/window 64x36/window 16384x16384/' base.scene >huge_window.scene
quick 1 "$cloudscene" huge_window.scene --headless -o f.png
err_has "huge_window.scene:4:13: error: a window of 16384 x 16384 pixels is more than the limit of 67108864"

# --- 2. an up vector along the view: an error, not a picture of one colour ---------------
(cat base.render; echo "up vector <0, 0, 5>") >up.render
quick 1 "$cloudrender" up.render -o up.png --quiet
err_has "up.render:9:11: error: the up vector must not be parallel to the view direction"
[ -e up.png ] && fail "a parallel up vector wrote a picture"

# --- 3. endless and blocking inputs -----------------------------------------------------
variant zero 's|^cloud tiny.txt|cloud /dev/zero|'
quick 1 "$cloudrender" zero.render -o zero.png
err_has "/dev/zero: error: cannot read: it is a device, not a density file"
ln -s /dev/zero zero.txt
variant zerolink 's|^cloud tiny.txt|cloud zero.txt|'
quick 1 "$cloudrender" zerolink.render -o zero.png
err_has "is a device"
quick 1 "$cloudgen" /dev/zero -o never.txt
quick 1 "$cloudrender" /dev/urandom -o never.png
quick 1 "$cloudscene" /dev/zero --headless -o f.png
quick 1 "$cloudcompare" /dev/zero tiny.txt
printf '1\n1\n2\n0.5\0GARBAGE\n' >nul.txt
variant nul 's|^cloud tiny.txt|cloud nul.txt|'
quick 1 "$cloudrender" nul.render -o nul.png
err_has "nul.txt:4:4: error: not a density file: a byte that is not text"
printf 'cloud\nminimal coordinates <0, 0, 0>\0\n' >nul.cloud
quick 1 "$cloudgen" nul.cloud -o nul-cloud.txt
err_has "nul.cloud:2:30: error: unexpected NUL byte"
mkfifo fifo.txt
variant fifo 's|^cloud tiny.txt|cloud fifo.txt|'
quick 1 "$cloudrender" fifo.render -o fifo.png
err_has "fifo.txt:1: error: expected the grid dimension nx, found end of file"
cp -r set fifo-set && rm fifo-set/base_view00.png && mkfifo fifo-set/base_view00.png
sed 's|set/base.views|fifo-set/base.views|' base.scene >fifo.scene
quick 1 "$cloudscene" fifo.scene --headless -o f.png
err_has "base_view00.png: error: cannot read: it is not a regular file, not a picture"
quick 1 "$cloudscene" base.scene --headless -o 'f%d.png' --path fifo.txt
[ -e never.txt ] || [ -e never.png ] || [ -e nul.png ] || [ -e fifo.png ] && fail "a refused input left an output"

# --- 4. --out-dir holding someone else's files ------------------------------------------
mkdir mixed && : >mixed/base.views && echo "keep me" >mixed/precious.txt
quick 1 "$cloudrender" base.render --views 2 --out-dir mixed --quiet
err_has "mixed: error: exists and is not an empty folder or a view set named 'base' with a readable manifest"
[ "$(cat mixed/precious.txt 2>/dev/null)" = "keep me" ] || fail "--out-dir deleted an unrelated file"
cp -r set grown && echo "keep me" >grown/notes.txt
quick 1 "$cloudrender" base.render --views 2 --out-dir grown --quiet
err_has "grown: error: holds 'notes.txt', which the view set 'base.views' there does not name"
[ "$(cat grown/notes.txt 2>/dev/null)" = "keep me" ] || fail "--out-dir deleted an unrelated file beside a set"
[ -e grown/base_view00.png ] || fail "a refused --out-dir lost its pictures"
quick 0 "$cloudrender" base.render --views 2 --out-dir set --quiet   # its own previous set: replaced
[ -e set/base.views ] || fail "a previous view set was not replaced"

# --- 5. special files and links as outputs ----------------------------------------------
mkfifo out.fifo
timeout 20 cat out.fifo >fifo.bytes &   # bounded: a replaced FIFO would leave it waiting
reader=$!
quick 0 "$cloudgen" tiny.cloud -o out.fifo
wait "$reader"
[ -p out.fifo ] || fail "-o FIFO replaced the FIFO"
cmp -s fifo.bytes tiny.txt || fail "-o FIFO did not write the grid into it"
quick 1 "$cloudgen" tiny.cloud -o out.fifo   # nobody reads: an error, not a wait
err_has "cannot write: a FIFO that nobody reads"
[ -p out.fifo ] || fail "-o FIFO without a reader replaced the FIFO"
# A character device of our own (the null device's numbers), not /dev/null itself: a
# regression must not be able to damage the machine that runs the test.
if mknod "$work/null" c 1 3 2>/dev/null; then
    quick 0 "$cloudgen" tiny.cloud -o "$work/null"
    [ -c "$work/null" ] || fail "-o DEVICE replaced the device"
fi
# /dev/stdout is a magic link to a pipe or a file: written through, never replaced
[ "$("$cloudgen" tiny.cloud -o /dev/stdout | cmp - tiny.txt && echo same)" = same ] ||
    fail "-o /dev/stdout into a pipe did not write the grid"
"$cloudgen" tiny.cloud -o /dev/stdout >stdout.txt || fail "-o /dev/stdout into a file failed"
cmp -s stdout.txt tiny.txt || fail "-o /dev/stdout into a file did not write the grid"
[ -L /dev/stdout ] || fail "-o /dev/stdout replaced the link"
if [ -c /dev/full ]; then
    quick 1 "$cloudgen" tiny.cloud -o /dev/full
    err_has "No space left on device"
fi
echo old >target.txt && ln -s target.txt link.txt
quick 0 "$cloudgen" tiny.cloud -o link.txt
[ -L link.txt ] || fail "-o LINK replaced the link"
cmp -s target.txt tiny.txt || fail "-o LINK did not write its target"
mkdir sub && ln -s sub/made.txt dangling.txt
quick 0 "$cloudgen" tiny.cloud -o dangling.txt
[ -L dangling.txt ] && cmp -s sub/made.txt tiny.txt || fail "-o DANGLING-LINK did not create its target"
ln -s loop1 loop2 && ln -s loop2 loop1
quick 1 "$cloudgen" tiny.cloud -o loop1
err_has "loop1: error: cannot write:"
chmod 640 target.txt
quick 0 "$cloudgen" tiny.cloud -o target.txt
[ "$(stat -c %a target.txt)" = 640 ] || fail "replacing a file changed its mode to $(stat -c %a target.txt)"
quick 1 "$cloudgen" tiny.cloud -o sub
no_temporaries "$work" "special outputs"

# --- 6. signals remove temporaries -------------------------------------------------------
cat >big.cloud <<'EOF'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <399, 399, 399>
ellipsoid center <200, 200, 200> semiaxis <190, 190, 190> center density 0.9 border density 0.1
EOF
for sig in INT TERM HUP; do
    # a background job starts with SIGINT ignored; the subshell gives it back
    (trap - INT; exec "$cloudgen" big.cloud -o "big-$sig.txt") &
    pid=$!
    for _ in $(seq 100); do [ -n "$(find . -maxdepth 1 -name "big-$sig.txt.tmp-*")" ] && break; sleep 0.05; done
    kill -"$sig" "$pid"
    wait "$pid"
    [ $? -gt 128 ] || fail "SIGNAL $sig did not end cloudgen"
    no_temporaries "$work" "cloudgen after SIG$sig"
    [ -e "big-$sig.txt" ] && fail "SIG$sig left a partial big-$sig.txt"
done
variant slow 's/^resolution 16x16/resolution 96x96/'
for sig in TERM INT; do
    (trap - INT; exec "$cloudrender" slow.render --views 8 --out-dir "sig-$sig" --quiet) &
    pid=$!
    for _ in $(seq 100); do [ -n "$(find . -maxdepth 1 -name "sig-$sig.tmp-*")" ] && break; sleep 0.05; done
    kill -"$sig" "$pid"
    wait "$pid"
    [ -n "$(find . -maxdepth 1 -name "sig-$sig*")" ] && fail "SIG$sig left $(find . -maxdepth 1 -name "sig-$sig*")"
done

# --- 7. a picture whose header claims 16000 x 16000 -------------------------------------
bomb=$src/tests/data/bomb_16000.png
cp -r set bomb-set && cp "$bomb" bomb-set/base_view01.png
sed 's|set/base.views|bomb-set/base.views|' base.scene >bomb.scene
# Under 400 MB: a decoded 16000² picture would take 1 GB (8 bit) or 4 GB (float).
if bash -c 'ulimit -v 400000 && exec "$0" --version' "$cloudscene" >/dev/null 2>&1; then
    limited=(bash -c 'ulimit -v 400000 && exec "$0" "$@"')
else # sanitizers reserve terabytes of address space: cap each allocation instead
    limited=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=400")
fi
quick 1 "${limited[@]}" "$cloudscene" bomb.scene --headless -o f.png
err_has "base_view01.png: error: PNG of 16000 x 16000 pixels (the limit is 16384 per side and 67108864 pixels)"
quick 1 "${limited[@]}" "$cloudcompare" "$bomb" "$bomb"
err_has "bomb_16000.png: error: PNG of 16000 x 16000 pixels"
# a picture of a set must have the first one's size, checked before it is decoded
cp -r set odd-set && cp set/base_shadow.png odd-set/base_view01.png
sed 's|set/base.views|odd-set/base.views|' base.scene >odd.scene
quick 1 "$cloudscene" odd.scene --headless -o f.png
err_has "where 16 x 16 were expected"

# --- 8. files from someone else ---------------------------------------------------------
(cat base.render; echo "output ../../x.png") >escape.render
quick 1 "$cloudrender" escape.render
err_has "escape.render:9:8: error: the output name must be a plain file name in the parameter file's folder"
(cat base.render; echo "output /tmp/abs.png") >abs.render
quick 1 "$cloudrender" abs.render
err_has "abs.render:9:8:"
variant passwd 's|^cloud tiny.txt|cloud ../../../../../../etc/passwd|'
quick 1 "$cloudrender" passwd.render -o p.png
err_has "not a density file: it must begin with the grid dimension nx"
err_lacks "root"
sed 's|set/base.views|../../../../../../etc/passwd|' base.scene >passwd.scene
quick 1 "$cloudscene" passwd.scene --headless -o f.png
err_has "not a view-set manifest: it must begin with 'view set'"
err_lacks "root"
mkdir foreign && sed 's|"base_view00.png"|"../tiny.txt"|' set/base.views >foreign/base.views
sed 's|set/base.views|foreign/base.views|' base.scene >foreign.scene
quick 1 "$cloudscene" foreign.scene --headless -o f.png
err_has "a picture's name must be a plain file name in the manifest's folder"

# --- 9. positions where there is one -----------------------------------------------------
variant tiny_pixel 's/^pixel distance .*/pixel distance 1e-320/'
quick 1 "$cloudrender" tiny_pixel.render -o t.png
err_has "tiny_pixel.render:7:16: error: pixel distance must be between 1e-9 and 1e9, not 1e-320"
variant small_light 's/^light vector .*/light vector <1e-300, -2e-300, 0>/'
quick 0 "$cloudrender" small_light.render -o small_light.png --quiet   # a fine direction
sed 's/maximal coordinates <15, 15, 15>/maximal coordinates <1290, 1290, 1290>/' tiny.cloud >huge.cloud
quick 1 "$cloudgen" huge.cloud -o huge.txt
err_has "huge.cloud:3:21: error: the grid would hold 2151685171 voxels, more than the limit of 2147483648"

# --- 10. shape cumulus' relief, turrets and taper at their limits -------------------------
# Lobes far larger than the grid, a taper over a twentieth of the height of an ellipsoid
# smaller than a voxel, sparse turrets on one voxel, semi-axes 600 orders of magnitude
# apart: each a whole grid of densities in [0,1], in bounded time.
# limits NAME NX*NY*NZ LINES...: the description, then cloudgen must give that full grid
limits() {
    local name=$1 voxels=$2; shift 2
    printf '%s\n' "$@" >"$name.cloud"
    quick 0 "$cloudgen" "$name.cloud" -o "$name.txt"
    awk -v want="$voxels" 'NR <= 3 { n = NR == 1 ? $1 : n * $1; next }
        !($1 >= 0 && $1 <= 1) { bad = 1 } END { exit !(n == want && NR - 3 == want && !bad) }' \
        "$name.txt" || fail "$name.cloud did not give a full grid of densities in [0,1]"
}
grid16='cloud minimal coordinates <0,0,0> maximal coordinates <15,15,15>'
limits huge_lobes 4096 "$grid16" 'shape cumulus relief 2 lobe size 4096' \
    'ellipsoid center <8,8,8> semiaxis <0.01,0.01,0.01>' \
    'ellipsoid center <8,8,8> semiaxis <6,5,6> border density 0.7'
limits thin_taper 4096 "$grid16" 'shape cumulus taper 0.1 over 0.05 relief 2' \
    'ellipsoid center <8,8,8> semiaxis <0.05,0.01,0.05>'
limits one_voxel 1 'cloud minimal coordinates <0,0,0> maximal coordinates <0,0,0>' \
    'shape cumulus turrets 0.1 relief 2 taper 0.1 over 0.05 lobe size 4096' \
    'ellipsoid center <0,0,0> semiaxis <1,1,1>'
limits skewed 4096 "$grid16" 'shape cumulus relief 2 turrets 0.1 taper 0.1 over 0.05' \
    'ellipsoid center <8,8,8> semiaxis <1e300,1e-300,1>'
# ... and past them, or out of place: a positioned error and no grid
printf '%s\n' "$grid16" 'shape cumulus taper 0.5 over 0.3' '  taper 0.5 over 0.3' >twice.cloud
quick 1 "$cloudgen" twice.cloud -o twice.txt
err_has "twice.cloud:3:3: error: 'taper' given twice (first at line 2)"
printf '%s\n' "$grid16" 'noise octaves 3 relief 1' >no_shape.cloud
quick 1 "$cloudgen" no_shape.cloud -o no_shape.txt
err_has "no_shape.cloud:2:17: error: 'relief' must follow 'shape cumulus'"
printf '%s\n' "$grid16" 'shape cumulus turrets 0.1 relief 2.01' >past.cloud
quick 1 "$cloudgen" past.cloud -o past.txt
err_has "past.cloud:2:34: error: relief must be between 0.1 and 2, not 2.01"
[ -e twice.txt ] || [ -e no_shape.txt ] || [ -e past.txt ] && fail "a refused cumulus item left a grid"

no_temporaries "$work" "the whole script"
finish cli.hardening
