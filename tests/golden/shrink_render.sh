# shrink_render.sh — sourced by tests/golden/run_golden.sh and bench/validate.sh.
# shrink_render IN OUT WIDTH : copies a render parameter file with `resolution W x H`
# replaced by `resolution WIDTH x round(H*WIDTH/W)` and `pixel distance D` by D*W/WIDTH,
# so the framing stays. Each must occur once, on a line of its own (as in every bundled
# example); otherwise it says why on stderr and returns 1, never a silently unchanged file.
shrink_render() {
    local in=$1 out=$2 width=$3 line w=0 h=0 d="" n_res=0 n_pix=0
    shopt -s nocasematch
    # First pass: the full-size resolution (it may come after the pixel distance).
    while IFS= read -r line || [ -n "$line" ]; do
        if [[ $line =~ ^[[:space:]]*resolution[[:space:]]+([0-9]+)[[:space:]]*x[[:space:]]*([0-9]+)[[:space:]]*(#.*)?$ ]]; then
            w=$((10#${BASH_REMATCH[1]}))
            h=$((10#${BASH_REMATCH[2]}))
            n_res=$((n_res + 1))
        fi
    done <"$in"
    if [ "$n_res" -ne 1 ] || [ "$w" -le 0 ] || [ "$h" -le 0 ]; then
        shopt -u nocasematch
        echo "$in: wanted one 'resolution W x H' line, found $n_res" >&2
        return 1
    fi
    local new_h=$(((2 * h * width + w) / (2 * w)))
    [ "$new_h" -ge 1 ] || new_h=1
    : >"$out"
    while IFS= read -r line || [ -n "$line" ]; do
        if [[ $line =~ ^[[:space:]]*resolution[[:space:]] ]]; then
            line="resolution ${width}x${new_h}"
        elif [[ $line =~ ^[[:space:]]*pixel[[:space:]]+distance[[:space:]]+([0-9.eE+-]+)[[:space:]]*(#.*)?$ ]]; then
            d=$(awk -v d="${BASH_REMATCH[1]}" -v w="$w" -v n="$width" 'BEGIN { printf "%.9g", d * w / n }')
            line="pixel distance $d"
            n_pix=$((n_pix + 1))
        fi
        printf '%s\n' "$line" >>"$out"
    done <"$in"
    shopt -u nocasematch
    if [ "$n_pix" -ne 1 ]; then
        echo "$in: wanted one 'pixel distance D' line, found $n_pix" >&2
        return 1
    fi
}
