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
for name in cumulus_mediocris cumulus_congestus cumulus_humilis stratocumulus; do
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
    cat "$tools/world_ref.py" valley.scene ./*.render
    for name in cumulus_mediocris cumulus_congestus cumulus_humilis stratocumulus; do
        sha256sum "$(awk '$1 == "cloud" { print $2; exit }' "$name.render")"
    done
} | sha256sum | cut -c1-64)
[ -z "${REF_CACHE:-}" ] || mkdir -p "$REF_CACHE" || { echo "validate_scene: cannot make $REF_CACHE" >&2; exit 1; }
# name | camera X,Z,EYE,HEADING,PITCH | what it shows
views=(
    "observer|700,20,90,10,12|the scene's observer"
    "horizon|300,300,25,45,3|the horizon over the terrain"
    "below|520,620,20,0,80|up at the mediocris from below"
    "above|520,380,700,0,-55|down on the mediocris from above"
    "beside|1150,600,450,0,2|beside the congestus"
)
images=$src/docs/images
mkdir -p "$images"
table=$work/table.md
only=" ${VIEWPOINTS:-} "
for entry in "${views[@]}"; do
    IFS='|' read -r name camera what <<<"$entry"
    [ "$only" = "  " ] || [[ $only == *" $name "* ]] || continue
    (cd "$work" && "$build/src/scene/cloudscene" valley.scene --headless --size "$size" --camera "$camera" \
        -o "$work/$name.png" 2>"$work/$name.err") || { echo "cloudscene $name failed: $(cat "$work/$name.err")" >&2; exit 1; }
    t0=$(date +%s)
    key=$(echo "$world_hash $camera $spp $size" | sha256sum | cut -c1-16)
    cached=${REF_CACHE:+$REF_CACHE/$name-$key}
    if [ -n "$cached" ] && [ -s "$cached.npz" ] && [ -s "$cached.png" ]; then
        cp "$cached.npz" "$work/${name}_ref.npz" && cp "$cached.png" "$work/${name}_ref.png" || exit 1
        echo "$name: the reference from $cached"
    else
        "$py" "$tools/world_ref.py" "$work/valley.scene" "$work/${name}_ref" --size "$size" --camera "$camera" \
            --spp "$spp" >"$work/$name.ref.log" 2>&1 || { echo "world_ref $name failed: $(tail -5 "$work/$name.ref.log")" >&2; exit 1; }
        [ -z "$cached" ] || { cp "$work/${name}_ref.npz" "$cached.npz" && cp "$work/${name}_ref.png" "$cached.png"; } || exit 1
    fi
    t1=$(date +%s)
    line=$("$py" "$tools/framecmp.py" "$work/$name.png" "$work/${name}_ref.png" --clouds "$work/${name}_ref.npz" \
        --map "$images/scene_${name}_flip.png")
    cp "$work/$name.png" "$images/scene_${name}.png"
    cp "$work/${name}_ref.png" "$images/scene_${name}_ref.png"
    flip=$(echo "$line" | sed -n 's/.*flip \([0-9.]*\).*/\1/p')
    clouds=$(echo "$line" | sed -n 's/.*flip_clouds \([0-9.na]*\).*/\1/p')
    share=$(echo "$line" | sed -n 's/.*flip_clouds [0-9.na]* *(\{0,1\}\([0-9.]*\) *%\{0,1\}.*/\1/p')
    ratio=$(echo "$line" | sed -n 's/.*mean_ratio \([0-9.]*\).*/\1/p')
    echo "$name: $line (reference $((t1 - t0)) s)"
    echo "| $name ($what, \`--camera $camera\`) | $flip | ${clouds:-—} | $ratio |" >>"$table"
    echo "| ![](images/scene_${name}.png) | ![](images/scene_${name}_ref.png) | ![](images/scene_${name}_flip.png) |" >>"$work/gallery.md"
done
page=$src/docs/validation_scene.md
if [ "$only" != "  " ]; then
    [ -s "$table" ] || { echo "validate_scene: no viewpoint named${only% }" >&2; exit 2; }
    [ -f "$page" ] || { echo "validate_scene: no $page to put the rows into" >&2; exit 1; }
    # each new row replaces the page's row of its viewpoint, or follows the table's last row
    "$py" - "$page" "$table" "$work/gallery.md" <<'PY' || { echo "validate_scene: cannot update $page" >&2; exit 1; }
import re, sys
page, table, gallery = sys.argv[1:4]
lines = open(page).read().split("\n")
def merge(rows, key):
    for row in rows:
        at = [i for i, l in enumerate(lines) if key(l) == key(row)]
        if at:
            lines[at[0]] = row
        else:
            lines.insert(max(i for i, l in enumerate(lines) if key(l) is not None) + 1, row)
table_key = lambda l: (re.match(r"\| (\w+) \(", l) or [None, None])[1]
gallery_key = lambda l: (re.match(r"\| !\[\]\(images/scene_(\w+)\.png\)", l) or [None, None])[1]
merge(open(table).read().splitlines(), table_key)
merge(open(gallery).read().splitlines(), gallery_key)
open(page, "w").write("\n".join(lines))
PY
    echo "updated$only rows of $page ($(date -u +%Y-%m-%d), $size, $spp samples per pixel)"
    exit 0
fi
# the world as valley.scene says it, for the page's header
sky_line=$(awk 'tolower($1) == "sky" { $1 = ""; sub(/^ /, ""); sub(/ *#.*/, ""); print "the sky " $0; exit }' "$work/valley.scene")
sun_line=$(awk 'tolower($1) == "sun" && $2 ~ /^</ { sub(/^[^<]*/, ""); sub(/>.*/, ">"); print; exit }' "$work/valley.scene")
cloud_count=$(grep -c '^[[:space:]]*cloud ' "$work/valley.scene")
{
    echo "# Validation: cloudscene's frames of one world"
    echo
    echo "Made by \`bench/validate_scene.sh\` ($(date -u +%Y-%m-%d), $size, world_ref.py at $spp samples per"
    echo "pixel, cloudscene headless on llvmpipe). \`examples/valley.scene\`: the terrain, $sky_line,"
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
    cat "$src/bench/validation_scene_notes.md" 2>/dev/null
} >"$page"
echo "wrote $page"
