#!/usr/bin/env bash
# lpe-comp run on EXRs whose windows are not the usual (0, 0) to the frame's size, written by
# oiiotool as another renderer would: a moved display window, overscan and a crop. layers.exr
# and comp.exr keep both windows exactly, the layers still sum to the beauty, and the previews
# show the display window, black where the file has no pixels. Parts with data windows of their
# own (an autocrop) are read into their union. A truncated copy is refused in one line that
# names the file once.
#   exr_windows.sh LPE_COMP
set -euo pipefail
comp=$(realpath "$1")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"

fail() {
    echo "FAILED: $*"
    exit 1
}
windows() {
    exrheader "$1" | sed -n 's/^\(data\|display\)Window (type box2i): //p' | tr '\n' ' '
}
png_size() {
    oiiotool --info "$1" | sed -n 's/.*: *\([0-9]*\) x *\([0-9]*\),.*/\1x\2/p'
}
# The 8-bit values of pixel (X, Y) of a PNG, e.g. "0 0 0".
png_pixel() {
    oiiotool --dumpdata "$1" | sed -n "s/^ *Pixel ($2, $3): \([0-9 ]*\) (.*/\1/p" | sed 's/ *$//'
}

cat >comp.toml <<'EOF'
[input]
exr = "unset.exr"
[[layer]]
name = "a"
[[layer]]
name = "b"
EOF

# case DATA_SIZE DATA_ORIGIN DISPLAY PREVIEW_SIZE then pairs "X,Y black|lit"
case_of() {
    local name=$1 size=$2 origin=$3 display=$4 preview=$5
    shift 5
    # Beauty = a + b exactly (halves of representable values).
    oiiotool --pattern constant:color=0.5,0.25,0.125,0.25,0.125,0.0625,0.25,0.125,0.0625 \
        "$size" 9 --chnames R,G,B,a.R,a.G,a.B,b.R,b.G,b.B --origin "$origin" --fullsize "$display" \
        -o "$name.exr"
    "$comp" run comp.toml --exr "$name.exr" -o "$name" >"$name.txt" || fail "$name: run failed"
    grep -q "ok .*the layers' pixels sum to the beauty" "$name.txt" || fail "$name: sum check"
    local want
    want=$(windows "$name.exr")
    for out in layers comp; do
        [[ "$(windows "$name/$out.exr")" == "$want" ]] ||
            fail "$name/$out.exr has windows $(windows "$name/$out.exr"), the input $want"
    done
    "$comp" check "$name/layers.exr" --layer a --layer b >/dev/null || fail "$name: check"
    [[ "$(png_size "$name/previews/beauty.png")" == "$preview" ]] ||
        fail "$name: preview is $(png_size "$name/previews/beauty.png"), not $preview"
    for probe in "$@"; do
        local xy=${probe% *} expect=${probe#* } value
        value=$(png_pixel "$name/previews/beauty.png" "${xy%,*}" "${xy#*,}")
        [[ -n "$value" ]] || fail "$name: no preview pixel ($xy)"
        if [[ "$expect" == black ]]; then
            [[ "$value" == "0 0 0" ]] || fail "$name: preview pixel ($xy) is $value, not black"
        else
            [[ "$value" != "0 0 0" ]] || fail "$name: preview pixel ($xy) is black"
        fi
    done
    echo "$name: windows $want kept, preview $preview"
}

case_of moved 100x50 +10+10 100x50+10+10 100x50 "0,0 lit" "99,49 lit"
case_of overscan 48x24 -4-2 40x20+0+0 40x20 "0,0 lit" "39,19 lit"
case_of crop 20x10 +4+2 40x20+0+0 40x20 "0,0 black" "4,2 lit" "23,11 lit" "24,11 black" "39,19 black"
grep -q "note: the data window (4, 2) to (23, 11) is not the display window (0, 0) to (39, 19)" \
    crop.txt || fail "crop: the report does not say the windows differ"

# Autocrop: one part per AOV, each with its own bounding box, as Arnold writes them; the beauty
# (oiiotool's sum of the two) has the union of theirs. They are placed in the union, which the
# outputs keep, and sum to the beauty.
pattern() {  # NAME COLOUR SIZE ORIGIN
    oiiotool --pattern "constant:color=$2" "$3" 3 --chnames R,G,B --origin "$4" \
        --fullsize 12x10+0+0 --attrib oiio:subimagename "$1" -o "$1.exr"
}
pattern lighting 0.25,0.125,0.0625 4x4 +2+3
pattern gi 0.5,0.25,0.125 8x5 +4+0
oiiotool lighting.exr gi.exr --add --fullsize 12x10+0+0 --attrib oiio:subimagename rgba -o rgba.exr
oiiotool rgba.exr lighting.exr gi.exr --siappendall -o autocrop.exr
"$comp" check autocrop.exr --layer lighting --layer gi >autocrop_check.txt 2>&1 ||
    fail "autocrop: check: $(cat autocrop_check.txt)"
sed -e 's/^name = "a"/name = "lighting"/' -e 's/^name = "b"/name = "gi"/' comp.toml >autocrop.toml
"$comp" run autocrop.toml --exr autocrop.exr -o autocrop >autocrop.txt || fail "autocrop: run failed"
[[ "$(windows autocrop/layers.exr)" == "(2 0) - (11 6) (0 0) - (11 9) " ]] ||
    fail "autocrop/layers.exr has windows $(windows autocrop/layers.exr)"
echo "autocrop: parts placed in the union $(windows autocrop/layers.exr)"

# Truncated: one line on stderr, the file named once, exit status 2.
size=$(stat -c %s moved.exr)
head -c $((size * 3 / 4)) moved.exr >cut.exr
status=0
"$comp" check cut.exr 2>cut.err >/dev/null || status=$?
[[ $status -eq 2 ]] || fail "truncated: exit status $status, not 2"
[[ $(wc -l <cut.err) -eq 1 ]] || fail "truncated: the message is not one line: $(cat cut.err)"
grep -Eq '^lpe-comp: error: (bad file: )?cut\.exr: is truncated: rows [0-9]+ to 59 of part 0 are missing \(the file ends at byte [0-9]+\)$' \
    cut.err || fail "truncated: $(cat cut.err)"
echo "truncated: $(cat cut.err)"
