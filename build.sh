#!/usr/bin/env bash
# build.sh — set up, build and run on a fresh Debian/Ubuntu machine.
#
#   ./build.sh demo   install what is missing, build, and run the whole pipeline on the
#                     bundled examples: generate the clouds, render them, bake their view
#                     sets and open the fly-through (or, with no display, write frames)
#   ./build.sh test   install what is missing, build, and run the whole test suite:
#                     warnings-as-errors build + CTest, ASan/UBSan build + CTest,
#                     a short libFuzzer run over every parser, and an install check
#
# Packages are installed with apt-get (through sudo when not root) only when missing.
set -euo pipefail
cd "$(dirname "$0")"

packages=(build-essential cmake ninja-build pkg-config libcglm-dev help2man
          clang libclang-rt-14-dev libglfw3-dev libgl-dev libosmesa6-dev xvfb xauth xdotool libopenexr-dev libpng-dev
          libopenvdb-dev libopenvdb-tools libboost-dev)
fuzz_seconds=${FUZZ_SECONDS:-20}

install_missing() {
    local missing=()
    for p in "${packages[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return
    echo "==> installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
    echo "==> building preset $1"
    cmake --preset "$1" >/dev/null
    cmake --build --preset "$1"
}

demo() {
    install_missing
    build release
    local bin=$PWD/build/release/src demo=build/demo
    mkdir -p "$demo"
    cp examples/*.cloud examples/*.render examples/valley.scene "$demo"/
    cd "$demo"
    # the clouds of valley.scene: cumulus of real optical depths at 5 m voxels (issue 15)
    for cloud in cumulus_mediocris cumulus_congestus cumulus_humilis stratocumulus; do
        local data
        data=$(awk '$1 == "cloud" { print $2; exit }' "$cloud.render") # the grid the .render names
        echo "==> cloudgen $cloud.cloud -o $data, cloudrender $cloud.render --method full --views oct:16"
        "$bin/generator/cloudgen" "$cloud.cloud" -o "$data" --summary
        # every order (method full), not the thesis' three
        "$bin/renderer/cloudrender" "$cloud.render" --method full --order 0 --quiet   # $cloud.png, .exr
        # 16 x 16 views over the sphere at 128 px (about 30 s a cloud; 45 MB of textures)
        "$bin/renderer/cloudrender" "$cloud.render" --method full --order 0 --views oct:16 --view-size 128 # $cloud-views/
    done
    if [ -n "${DISPLAY:-}" ] && "$bin/scene/cloudscene" valley.scene; then
        echo "==> the fly-through ran in a window; its files are in $demo/"
    else
        printf '%s\n' "700 20 90 10 12" "760 400 60 20 20" "450 470 30 0 80" >flight.path
        "$bin/scene/cloudscene" valley.scene --headless --path flight.path -o "frame%d.png"
        echo "==> no display: wrote headless frames $demo/frame0.png, frame1.png, frame2.png"
        echo "    (run it with a display for the window: cd $demo && $bin/scene/cloudscene valley.scene)"
    fi
}

fuzz_smoke() {
    build fuzz
    for target in cloud_desc render_params density scene_file viewset_manifest \
                  image_png image_exr scene_load flight vdb; do
        echo "==> fuzzing $target for ${fuzz_seconds} s"
        local scratch
        scratch=$(mktemp -d)
        # New inputs go to a scratch folder; the kept corpus in fuzz/corpus is only read.
        # The fuzzer's own exit status is the verdict: libFuzzer stops with a non-zero one on
        # a crash, leak or timeout of the target. (The vdb target reads each input in a child
        # process; when OpenVDB crashes there, the child leaves a crash-* file although the
        # target handled it as it should, so files alone do not decide.)
        local code=0
        build/fuzz/fuzz/fuzz_"$target" -max_total_time="$fuzz_seconds" -max_len=4096 \
            -print_final_stats=1 -artifact_prefix="$scratch/" "$scratch" "fuzz/corpus/$target" \
            >"$scratch.log" 2>&1 || code=$?
        tail -n 4 "$scratch.log"
        if [ "$code" -ne 0 ]; then
            echo "fuzzer found a problem in $target (exit $code): $(ls "$scratch"/crash-* "$scratch"/leak-* "$scratch"/timeout-* 2>/dev/null | tail -n 1)"
            grep -m 5 -E "ERROR|SUMMARY" "$scratch.log"
            exit 1
        fi
        rm -f "$scratch.log"
        rm -rf "$scratch"
    done
}

install_check() {
    local prefix
    prefix=$(mktemp -d)
    cmake --install build/ci --prefix "$prefix" >/dev/null
    for f in bin/cloudgen share/man/man1/cloudgen.1 bin/cloudcompare share/man/man1/cloudcompare.1 bin/cloudrender share/man/man1/cloudrender.1 bin/cloudscene share/man/man1/cloudscene.1; do
        [ -e "$prefix/$f" ] || { echo "install check: $f is missing"; exit 1; }
    done
    "$prefix/bin/cloudgen" --version
    rm -rf "$prefix"
    echo "==> install check passed"
}

run_tests() {
    install_missing
    build ci
    ctest --preset ci -j "$(nproc)"
    build asan
    ctest --preset asan -j "$(nproc)"
    fuzz_smoke
    install_check
    echo "==> all tests passed"
}

case "${1:-}" in
demo) demo ;;
test) run_tests ;;
*) echo "usage: $0 demo|test" >&2; exit 2 ;;
esac
