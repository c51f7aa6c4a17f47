#!/usr/bin/env bash
# Render every picture the README and docs/ show into docs/img/, with the
# shipped timelines as they are (the default tone curve, filmic, and
# exposure 0), so that the pictures show what a user's own render gives:
#   scripts/readme-pictures.sh
# Needs a release build of hilight (made here), ffmpeg for the zoomed rim
# and, for the viewer's screenshot, Debian's chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
hilight=target/release/hilight
img=docs/img
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p "$img"

# The default sequence: front-lit (frame 1, azimuth 0°) and edge-lit
# (frame 22, azimuth 161°), and where in the orbit the models part.
"$hilight" render sequences/default.json --out "$out/default" --quiet
cp "$out/default/png/compare/default.0001.png" "$img/default-front-lit.png"
cp "$out/default/png/compare/default.0022.png" "$img/default-edge-lit.png"
cp "$out/default/default-differences.png" "$img/default-differences.png"

# Figure 7, MgO: edge-lit against front-lit, frame 24, the contact sheet
# and the differences.
"$hilight" render sequences/figure7-mgo.json --out "$out/figure7-mgo" --quiet
cp "$out/figure7-mgo/png/compare/figure7-mgo.0024.png" "$img/figure7-mgo.png"
cp "$out/figure7-mgo/figure7-mgo-contact.png" "$img/figure7-mgo-contact.png"
cp "$out/figure7-mgo/figure7-mgo-differences.png" "$img/figure7-mgo-differences.png"
"$hilight" render sequences/figure7-aluminum.json --out "$out/figure7-aluminum" --frames 24 --quiet
cp "$out/figure7-aluminum/png/compare/figure7-aluminum.0024.png" "$img/figure7-aluminum.png"

# The teapot (frame 14 of its orbit) and Figure 8's textured shininess.
"$hilight" render sequences/teapot-orbit.json --out "$out/teapot" --frames 14 --quiet
cp "$out/teapot/png/compare/teapot-orbit.0014.png" "$img/teapot.png"
"$hilight" render sequences/figure8-shininess.json --out "$out/figure8" --frames 12 --quiet
cp "$out/figure8/png/compare/figure8-shininess.0012.png" "$img/figure8.png"

# docs/sampling.md: the edge-lit MgO rim (Torrance-Sparrow, 192², azimuth
# 165°), 1 sample against adaptive, the same 40×72 pixels of each zoomed 5×.
for samples in 1 adaptive; do
    python3 - "$samples" "$out/rim-$samples.json" <<'EOF'
import json, sys
timeline = {
    "name": "rim", "frames": 1, "resolution": [192, 192], "ambient": 0.05,
    "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}],
    "lights": [{"type": "directional", "keys": [{"frame": 1, "azimuth": 165, "elevation": 0}]}],
    "models": ["torrance-sparrow"],
    "output": {"movie": False, "viewer": False},
}
if sys.argv[1] != "adaptive":
    timeline["samples"] = int(sys.argv[1])
json.dump(timeline, open(sys.argv[2], "w"))
EOF
    "$hilight" render "$out/rim-$samples.json" --out "$out/rim-$samples" --quiet
done
zoom="crop=40:72:150:60,scale=200:360:flags=neighbor"
ffmpeg -v error -y -i "$out/rim-1/png/torrance-sparrow/rim.0001.png" \
    -i "$out/rim-adaptive/png/torrance-sparrow/rim.0001.png" \
    -filter_complex "[0]$zoom,pad=204:360:0:0:white[a];[1]$zoom[b];[a][b]hstack" \
    "$img/adaptive-rim.png"

# The lobes of Figures 5 and 6.
"$hilight" lobe --material aluminum --incidence 30,70 --png "$img/lobe-aluminum.png" > /dev/null
"$hilight" lobe --material mgo --incidence 30,70 --png "$img/lobe-mgo.png" > /dev/null

# The viewer on the default sequence, edge-lit, one stop down ($out is an
# absolute path: mktemp makes one).
for browser in chromium chromium-browser; do
    if command -v "$browser" > /dev/null; then
        "$browser" --headless=new --no-sandbox --disable-gpu --disable-background-networking \
            --disable-component-update --disable-sync --no-first-run \
            --user-data-dir="$out/profile" --window-size=1500,1300 --virtual-time-budget=8000 \
            --screenshot="$img/viewer.png" \
            "file://$out/default/index.html#frame=22&exposure=-1&a=1&b=3" 2> /dev/null
        break
    fi
done
ls -l "$img"
