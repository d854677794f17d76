#!/usr/bin/env bash
# validate_scene.sh — cloudscene's frames of one world (SPEC §10) against a path tracer's
# picture of the same world, and docs/validation_scene.md with the figures and images.
#
# examples/valley.scene's view sets are baked in a temporary copy of examples/ (cloudgen,
# then `cloudrender NAME.render --views oct:16 --view-size 128`: method full under the scene's sky and sun),
# then for each viewpoint below cloudscene draws a frame (headless, llvmpipe) and
# ../shared/tools/world_ref.py path-traces the world (Mitsuba 3: the terrain mesh, the
# Preetham sky, the sun, each cloud's grid as a medium) through cloudscene's camera;
# ../shared/tools/framecmp.py gives FLIP over the whole frame and over cloud pixels. The
# frames, references and FLIP maps go to docs/images/scene_*.png.
# These tools are measuring instruments, not test dependencies: nothing in CTest runs this.
#
# Usage: bench/validate_scene.sh BUILD_DIR [SPP] [WxH]   (defaults 1024 and 320x180)
# VIEWPOINTS="NAME ..." runs only those of the viewpoints below and puts their rows and
# images into the page as it stands (replacing theirs, or after the others), so that one
# viewpoint can be measured again, or added, without hours of the others' references.
# REF_CACHE=DIR keeps each reference there and reuses it when nothing it depends on has
# changed (world_ref.py, valley.scene, the examples' .render files and baked grids, the
# viewpoint, samples and size: their SHA-256 is its name), so that a change to cloudscene
# is measured again in minutes.
# WORLD=DIR measures another world the same way: DIR/world.scene, a scene whose clouds are
# the examples' view sets (`cloud NAME-views/NAME.views position ...`), and DIR/viewpoints,
# one `NAME|X,Z,EYE,HEADING,PITCH|what it shows` a line. Each example it names is baked
# under the scene's sun and sky (its .render's light vector, sky and sun colour replaced by
# the scene's); the page is docs/validation_world_<DIR's name>.md, its images
# docs/images/<DIR's name>_*.png. bench/validation/heldout/ is such a world.
# REF_SECOND=SEED also path-traces each reference with that seed (cached like the first)
# and prints FLIP between the two: the reference's own noise, the floor of the measure
# (the page is not changed by it).
set -u
export LC_ALL=C
build=$(cd "${1:-build}" && pwd) || { echo "validate_scene: no build folder ${1:-build}" >&2; exit 2; }
spp=${2:-1024}
size=${3:-320x180}
src=$(cd "$(dirname "$0")/.." && pwd)
tools=$src/../shared/tools
[ -d "$tools" ] || tools=/work/shared/tools
py=$("$tools/setup_reference.sh") || { echo "validate_scene: no reference python" >&2; exit 1; }
export GALLIUM_DRIVER=${GALLIUM_DRIVER:-llvmpipe}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src"/examples/* "$work/"
images=$src/docs/images
if [ -n "${WORLD:-}" ]; then
    world=$(cd "$WORLD" && pwd) || { echo "validate_scene: no world folder $WORLD" >&2; exit 2; }
    [ -f "$world/world.scene" ] && [ -f "$world/viewpoints" ] ||
        { echo "validate_scene: $world needs world.scene and viewpoints" >&2; exit 2; }
    tag=$(basename "$world")
    scene=world.scene
    cp "$world/world.scene" "$work/$scene"
    page=$src/docs/validation_world_$tag.md
    prefix=${tag}_
else
    world=
    scene=valley.scene
    page=$src/docs/validation_scene.md
    prefix=scene_
fi
# the examples the scene's clouds are the view sets of, in its order
names=$(awk 'tolower($1) == "cloud" { n = $2; sub(/-views\/.*/, "", n); print n }' "$work/$scene")
for name in $names; do
    [ -f "$work/$name.render" ] || { echo "validate_scene: $scene names $name, which is not an example" >&2; exit 2; }
    if [ -n "$world" ]; then
        # baked under the world's sun and sky: its light vector, sky and sun colour
        awk -v scene="$work/$scene" '
            BEGIN {
                while ((getline line < scene) > 0) {
                    sub(/[ \t]*#.*/, "", line)
                    split(line, w, " ")
                    if (tolower(w[1]) == "sun") {
                        is_colour = tolower(w[2]) ~ /^colou?r/
                        sub(/^[^<]*/, "", line)
                        if (is_colour) colour = line; else sun = line
                    } else if (tolower(w[1]) == "sky") { sub(/^[ \t]*/, "", line); sky = line }
                }
                if (sun == "") { print "validate_scene: no sun in " scene > "/dev/stderr"; exit 1 }
            }
            tolower($1 " " $2) == "light vector" { print "light vector " sun; next }
            tolower($1) == "sky" || tolower($1 " " $2) == "sun colour" { next }
            { print }
            END { if (sky != "") print sky; if (colour != "") print "sun colour " colour }
        ' "$work/$name.render" >"$work/$name.render.new" && mv "$work/$name.render.new" "$work/$name.render" ||
            { echo "validate_scene: cannot set $name.render's sun and sky" >&2; exit 1; }
    fi
    # The reference reads text density files and an `extinction` item only: bake from the
    # same grid as text (the round trip is exact) with beta = 1500 W / R per km written out.
    awk '
        tolower($1) == "cloud" && $2 ~ /\.vdb$/ { sub(/\.vdb$/, ".txt", $2) }
        tolower($1 " " $2 " " $3) == "liquid water content" { w = $4; next }
        tolower($1 " " $2) == "droplet radius" { r = $3; next }
        { print }
        END { if (w != "" && r != "") printf "extinction %.9g\n", 1500 * w / r }
    ' "$work/$name.render" >"$work/$name.render.new" && mv "$work/$name.render.new" "$work/$name.render"
    data=$(awk '$1 == "cloud" { print $2; exit }' "$work/$name.render")
    (cd "$work" && "$build/src/generator/cloudgen" "$name.cloud" -o "$data" &&
        "$build/src/renderer/cloudrender" --quiet "$name.render" ${VIEWS:---views oct:16 --view-size 128}) ||
        { echo "validate_scene: cannot bake $name" >&2; exit 1; }
done
# what every reference depends on but its viewpoint (REF_CACHE)
world_hash=$(cd "$work" && {
    cat "$tools/world_ref.py" "$scene" ./*.render
    for name in $names; do
        sha256sum "$(awk '$1 == "cloud" { print $2; exit }' "$name.render")"
    done
} | sha256sum | cut -c1-64)
[ -z "${REF_CACHE:-}" ] || mkdir -p "$REF_CACHE" || { echo "validate_scene: cannot make $REF_CACHE" >&2; exit 1; }
# name | camera X,Z,EYE,HEADING,PITCH | what it shows
if [ -n "$world" ]; then
    mapfile -t views < <(grep -v '^[[:space:]]*\(#\|$\)' "$world/viewpoints")
else
    views=(
        "observer|700,20,90,10,12|the scene's observer"
        "horizon|300,300,25,45,3|the horizon over the terrain"
        "below|520,620,20,0,80|up at the mediocris from below"
        "above|520,380,700,0,-55|down on the mediocris from above"
        "beside|1150,600,450,0,2|beside the congestus"
    )
fi
# reference NAME CAMERA TAG SEED: world_ref.py's picture of the viewpoint into
# $work/NAME_TAG.{npz,png}, with SEED (empty: the tool's default), from REF_CACHE when it
# holds one made from the same world, viewpoint, samples, size and seed
reference() {
    local name=$1 camera=$2 tag=$3 seed=$4 key cached
    key=$(echo "$world_hash $camera $spp $size${seed:+ seed $seed}" | sha256sum | cut -c1-16)
    cached=${REF_CACHE:+$REF_CACHE/$name-$key}
    if [ -n "$cached" ] && [ -s "$cached.npz" ] && [ -s "$cached.png" ]; then
        cp "$cached.npz" "$work/${name}_$tag.npz" && cp "$cached.png" "$work/${name}_$tag.png" || return 1
        echo "$name: the reference${seed:+ (seed $seed)} from $cached"
        return 0
    fi
    "$py" "$tools/world_ref.py" "$work/$scene" "$work/${name}_$tag" --size "$size" --camera "$camera" \
        --spp "$spp" ${seed:+--seed "$seed"} >"$work/$name.$tag.log" 2>&1 ||
        { echo "world_ref $name${seed:+ (seed $seed)} failed: $(tail -5 "$work/$name.$tag.log")" >&2; return 1; }
    [ -z "$cached" ] || { cp "$work/${name}_$tag.npz" "$cached.npz" && cp "$work/${name}_$tag.png" "$cached.png"; }
}
mkdir -p "$images"
table=$work/table.md
only=" ${VIEWPOINTS:-} "
for entry in "${views[@]}"; do
    IFS='|' read -r name camera what <<<"$entry"
    [ "$only" = "  " ] || [[ $only == *" $name "* ]] || continue
    (cd "$work" && "$build/src/scene/cloudscene" "$scene" --headless --size "$size" --camera "$camera" \
        -o "$work/$name.png" 2>"$work/$name.err") || { echo "cloudscene $name failed: $(cat "$work/$name.err")" >&2; exit 1; }
    t0=$(date +%s)
    reference "$name" "$camera" ref "" || exit 1
    t1=$(date +%s)
    line=$("$py" "$tools/framecmp.py" "$work/$name.png" "$work/${name}_ref.png" --clouds "$work/${name}_ref.npz" \
        --map "$images/${prefix}${name}_flip.png")
    cp "$work/$name.png" "$images/${prefix}${name}.png"
    cp "$work/${name}_ref.png" "$images/${prefix}${name}_ref.png"
    flip=$(echo "$line" | sed -n 's/.*flip \([0-9.]*\).*/\1/p')
    clouds=$(echo "$line" | sed -n 's/.*flip_clouds \([0-9.na]*\).*/\1/p')
    share=$(echo "$line" | sed -n 's/.*flip_clouds [0-9.na]* *(\{0,1\}\([0-9.]*\) *%\{0,1\}.*/\1/p')
    ratio=$(echo "$line" | sed -n 's/.*mean_ratio \([0-9.]*\).*/\1/p')
    echo "$name: $line (reference $((t1 - t0)) s)"
    if [ -n "${REF_SECOND:-}" ]; then
        # the reference's own noise: a second one with another seed, against the first
        reference "$name" "$camera" ref2 "$REF_SECOND" || exit 1
        line2=$("$py" "$tools/framecmp.py" "$work/${name}_ref2.png" "$work/${name}_ref.png" --clouds "$work/${name}_ref.npz")
        echo "$name: a second reference (seed $REF_SECOND) against the first: $line2"
    fi
    echo "| $name ($what, \`--camera $camera\`) | $flip | ${clouds:-—} | $ratio |" >>"$table"
    echo "| ![](images/${prefix}${name}.png) | ![](images/${prefix}${name}_ref.png) | ![](images/${prefix}${name}_flip.png) |" >>"$work/gallery.md"
done
if [ "$only" != "  " ]; then
    [ -s "$table" ] || { echo "validate_scene: no viewpoint named${only% }" >&2; exit 2; }
    [ -f "$page" ] || { echo "validate_scene: no $page to put the rows into" >&2; exit 1; }
    # each new row replaces the page's row of its viewpoint, or follows the table's last row
    "$py" - "$page" "$table" "$work/gallery.md" "$prefix" <<'PY' || { echo "validate_scene: cannot update $page" >&2; exit 1; }
import re, sys
page, table, gallery, prefix = sys.argv[1:5]
lines = open(page).read().split("\n")
def merge(rows, key):
    for row in rows:
        at = [i for i, l in enumerate(lines) if key(l) == key(row)]
        if at:
            lines[at[0]] = row
        else:
            lines.insert(max(i for i, l in enumerate(lines) if key(l) is not None) + 1, row)
table_key = lambda l: (re.match(r"\| (\w+) \(", l) or [None, None])[1]
gallery_key = lambda l: (re.match(r"\| !\[\]\(images/" + re.escape(prefix) + r"(\w+)\.png\)", l) or [None, None])[1]
merge(open(table).read().splitlines(), table_key)
merge(open(gallery).read().splitlines(), gallery_key)
open(page, "w").write("\n".join(lines))
PY
    echo "updated$only rows of $page ($(date -u +%Y-%m-%d), $size, $spp samples per pixel)"
    exit 0
fi
# the world as its scene says it, for the page's header
sky_line=$(awk 'tolower($1) == "sky" { $1 = ""; sub(/^ /, ""); sub(/ *#.*/, ""); print "the sky " $0; exit }' "$work/$scene")
sun_line=$(awk 'tolower($1) == "sun" && $2 ~ /^</ { sub(/^[^<]*/, ""); sub(/>.*/, ">"); print; exit }' "$work/$scene")
cloud_count=$(grep -c '^[[:space:]]*cloud ' "$work/$scene")
if [ -n "$world" ]; then
    title="a world the examples were not made for (bench/validation/$tag)"
    made="WORLD=bench/validation/$tag bench/validate_scene.sh"
    described="bench/validation/$tag/world.scene"
    notes=$world/notes.md
else
    title="one world"
    made="bench/validate_scene.sh"
    described="examples/valley.scene"
    notes=$src/bench/validation_scene_notes.md
fi
{
    echo "# Validation: cloudscene's frames of $title"
    echo
    echo "Made by \`$made\` ($(date -u +%Y-%m-%d), $size, world_ref.py at $spp samples per"
    echo "pixel, cloudscene headless on llvmpipe). \`$described\`: the terrain, $sky_line,"
    echo "the sun $sun_line, $cloud_count clouds whose view sets (\`${VIEWS:---views oct:16 --view-size 128}\`) were baked by"
    echo "\`method full\` under that sky and sun. FLIP: NVIDIA's perceptual error (0 = identical; two path-traced renders of"
    echo "the same world differ by 0.013–0.018). Target: ≤ 0.05 over the whole frame, ≤ 0.10 over cloud"
    echo "pixels (those whose ray crosses an optical depth ≥ 0.05 of cloud in the reference)."
    echo
    echo "| viewpoint | FLIP, whole frame | FLIP over cloud pixels | mean luminance, frame / reference |"
    echo "|---|---|---|---|"
    cat "$table"
    echo
    echo "| cloudscene | world_ref.py | FLIP map |"
    echo "|---|---|---|"
    cat "$work/gallery.md"
    echo
    cat "$notes" 2>/dev/null
} >"$page"
echo "wrote $page"
