#!/usr/bin/env bash
# hostile_sweep.sh — every kept fuzz input through the programs' command lines, as a user
# would pass it: each run must end within 30 s with exit 0, 1 or 2 (no signal), and leave
# no temporary file behind. The fuzz targets check the libraries; this checks the fronts.
# Usage: bench/hostile_sweep.sh [BUILD_DIR]   (default build/release; about a minute)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build/release}" 2>/dev/null && pwd) || { echo "hostile_sweep: no build folder ${1:-$root/build/release}" >&2; exit 1; }
bin=$build/src
corpus=$root/fuzz/corpus
for p in generator/cloudgen renderer/cloudrender scene/cloudscene tools/cloudcompare; do
    [ -x "$bin/$p" ] || { echo "hostile_sweep: no $bin/$p (build it first)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
runs=0 bad=0
# try NAME CMD...: one run, judged
try() {
    local name=$1; shift
    runs=$((runs + 1))
    timeout 30 "$@" >/dev/null 2>err.txt
    local rc=$?
    if [ "$rc" -gt 2 ]; then
        bad=$((bad + 1))
        echo "FAIL ($([ "$rc" -eq 124 ] && echo "hangs" || echo "exit $rc")): $name" >&2
    fi
}
cat >density.render <<'EOT'
render parameters
cloud d.txt <0, 0, 0>
observer <0, 0, -100>
view direction <0, 0, 1>
light vector <1, -2, 1>
picture plane distance 1
pixel distance 0.01
resolution 16x16
EOT
mkdir m
printf 'scene\nterrain size 16 spacing 16 height 25 seed 1\nsun <1, -2, 1>\ncloud m/a.views position <100, 100, 100>\n' >manifest.scene
for f in "$corpus"/cloud_desc/*; do try "cloudgen $f" "$bin/generator/cloudgen" "$f" -o out.txt; done
for f in "$corpus"/render_params/*; do cp "$f" x.render; try "cloudrender $f" "$bin/renderer/cloudrender" x.render -o out.png --quiet; done
for f in "$corpus"/density/* "$corpus"/vdb/*; do cp "$f" d.txt; try "density $f" "$bin/renderer/cloudrender" density.render -o out.png --quiet; done
for f in "$corpus"/scene_file/*; do cp "$f" s.scene; try "cloudscene $f" "$bin/scene/cloudscene" s.scene --headless --size 32x32 -o f.png; done
for f in "$corpus"/viewset_manifest/*; do cp "$f" m/a.views; try "manifest $f" "$bin/scene/cloudscene" manifest.scene --headless --size 32x32 -o f.png; done
for f in "$corpus"/image_png/* "$corpus"/image_exr/*; do cp "$f" img; try "cloudcompare $f" "$bin/tools/cloudcompare" img img; done
left=$(find . -name '*.tmp-*')
[ -z "$left" ] || { echo "FAIL: temporaries left: $left" >&2; bad=$((bad + 1)); }
echo "hostile_sweep: $runs runs, $bad failures"
[ "$bad" -eq 0 ]
