#!/usr/bin/env bash
# cli.vdb — OpenVDB density files (issue 13): cloudgen -o x.vdb round-trips to the same
# picture bit for bit; a fog volume that no code of ours wrote (vdb_tool's sphere) renders,
# and its grid is the sphere vdb_tool promises; transforms we cannot place, grids that are
# not float, densities outside [0,1] and damaged files are refused with a message.
# Usage: vdb.sh CLOUDGEN CLOUDRENDER MAKE_VDB VDB_CHECK SOURCE_DIR [child|in-process]
# (in-process: the sanitizer build, which reads OpenVDB files without the child process;
# the damaged-header checks, which only the child makes safe, are skipped there)
set -u
cloudgen=$1
cloudrender=$2
make_vdb=$3
vdb_check=$4
src=$5
reader=${6:-child}
. "$src/tests/cli/lib.sh"   # work, fail, expect, err_has, finish
cd "$work" || exit 1
cat >tiny.cloud <<'EOT'
cloud
minimal coordinates <0, 0, 0>
maximal coordinates <23, 15, 19>
noise factor 20
ellipsoid center <12, 8, 10> semiaxis <9, 5, 7> center density 0.9 border density 0.1
EOT
render() { # render NAME DATAFILE: NAME.exr of DATAFILE at the same camera
    cat >"$1.render" <<EOT
render parameters
cloud $2 <0, 30, 0>
observer <0, 32, -70>
view direction <0, 0, 1>
light vector <1, -2, 1>
picture plane distance 1.0
pixel distance 0.012
resolution 48x48
EOT
    expect 0 "$cloudrender" "$1.render" -o "$1.exr" --quiet
}

# cloudgen -o x.vdb and the text file render the same picture, bit for bit
expect 0 "$cloudgen" tiny.cloud -o tiny.txt
expect 0 "$cloudgen" tiny.cloud -o tiny.vdb
head -c 4 tiny.vdb | od -An -c | grep -q "B   D   V" || fail "tiny.vdb is not an OpenVDB file"
render from_text tiny.txt
render from_vdb tiny.vdb
cmp -s from_text.exr from_vdb.exr || fail "the VDB and the text file of one grid render differently"
# the format is the content's, not the name's
cp tiny.vdb disguised.txt && render disguised disguised.txt
cmp -s from_text.exr disguised.exr || fail "a VDB named .txt was not read as a VDB"
if command -v vdb_print >/dev/null; then
    vdb_print -l tiny.vdb >print.txt 2>&1 || fail "vdb_print cannot read cloudgen's VDB"
    grep -q "Name: density" print.txt || fail "cloudgen's VDB has no grid named density"
fi

# a fog volume that no code of ours wrote
if command -v vdb_tool >/dev/null; then
    vdb_tool -sphere d=40 r=1.0 -ls2fog -write sphere.vdb >/dev/null 2>&1 || fail "vdb_tool failed"
    expect 0 "$vdb_check" sphere.vdb sphere.txt     # checks the sphere, writes it as text
    render sphere_vdb sphere.vdb
    render sphere_txt sphere.txt
    cmp -s sphere_vdb.exr sphere_txt.exr || fail "vdb_tool's sphere renders differently from its text form"
else
    echo "note: no vdb_tool (libopenvdb-tools): the foreign-volume check is skipped" >&2
fi

# refusals: a clear message, exit 1, no picture
refuse() { # refuse KIND MESSAGE
    expect 0 "$make_vdb" "$1" "$1.vdb"
    render_refused "$1" "$1.vdb"
    err_has "$2"
}
render_refused() {
    sed "s|^cloud .*|cloud $2 <0, 30, 0>|" from_text.render >"$1.render"
    expect 1 "$cloudrender" "$1.render" -o "$1.exr" --quiet
    [ -e "$1.exr" ] && fail "$1: a refused volume left a picture"
}
refuse rotated "has a rotated, sheared, non-uniform or non-linear transform"
refuse nonuniform "has a rotated, sheared, non-uniform or non-linear transform"
refuse nofloat "holds no float grid"
refuse dense "is not within [0, 1]"
refuse negative "is not within [0, 1]"
# a grid's name is quoted without its control bytes: no escape sequence reaches the terminal
refuse escape "grid '?[31mred': density "
grep -q $'\033' "$work/err" && fail "a grid's name put an escape byte on stderr"
expect 0 "$make_vdb" named named.vdb
render named named.vdb   # reads 'density', not the first grid
head -c 200 tiny.vdb >truncated.vdb
render_refused truncated truncated.vdb
err_has "truncated.vdb: error: not a readable OpenVDB file"
{ head -c 4 tiny.vdb; head -c 3000 /dev/urandom; } >garbage.vdb
render_refused garbage garbage.vdb
err_has "garbage.vdb: error:"
# A real header over random bytes: OpenVDB trusts the lengths it reads, so it may try
# gigabytes or crash; its child process (vdb.cpp) makes that a clean error: at once where
# its address space is capped, within 25 s of wall time where it cannot be (ASan).
[ "$reader" = child ] || keep_list=""
for keep in ${keep_list-120 400 2000}; do
    { head -c "$keep" tiny.vdb; head -c 4000 /dev/urandom; } >"damaged$keep.vdb"
    sed "s|^cloud .*|cloud damaged$keep.vdb <0, 30, 0>|" from_text.render >damaged.render
    timeout 60 "$cloudrender" damaged.render -o damaged.exr --quiet >out 2>err
    code=$?
    [ "$code" -eq 1 ] || fail "a damaged VDB (header of $keep bytes) gave exit $code: $(head -c 200 err)"
    grep -q "damaged$keep.vdb: error:" err || fail "a damaged VDB gave no message: $(head -c 200 err)"
    [ "$(wc -l <err)" -le 1 ] || fail "OpenVDB printed on its own: $(head -c 300 err)"
done
[ -e damaged.exr ] && fail "a damaged VDB left a picture"
finish cli.vdb
