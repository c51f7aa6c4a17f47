#!/usr/bin/env bash
# Speed against the peers, measured in one run on this machine: hilight,
# Mitsuba 3 (llvm_ad_rgb) and POV-Ray 3.7 render the same 48-frame sphere
# orbit as sequences/bench-orbit.json (512², 1 sample, one directional light
# from azimuth 0 to 360 at elevation 10°, output written), and the script
# prints hilight's time per model-frame against each peer's per frame.
#
#   bench/peers.sh              compare (peers that are not installed are skipped)
#   bench/peers.sh --install    install the peers first (root: apt-get, pip), then compare
#
# Not part of the test suite. Needs python3; the hilight binary is built
# here with `cargo build --release`. Timings are wall-clock, one run each;
# ratios from one run on one machine, not a benchmark suite.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
TIMELINE="$ROOT/sequences/bench-orbit.json"
MITSUBA_VARIANT=llvm_ad_rgb

say() { printf '%s\n' "$*" >&2; }

install_peers() {
    say "== installing peers"
    if ! apt-get update -qq; then
        say "peers: apt-get update FAILED (no network to Debian's mirrors?): POV-Ray and libllvm19 may not install"
    fi
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq povray >/dev/null; then
        say "peers: installing POV-Ray (Debian package povray) FAILED: POV-Ray will be skipped"
    fi
    # Mitsuba's llvm_ad_rgb variant loads libLLVM at run time; with libLLVM 15
    # it aborts on its first kernel, so it needs 19.
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libllvm19 >/dev/null; then
        say "peers: installing libllvm19 FAILED: Mitsuba's $MITSUBA_VARIANT will be skipped"
    fi
    if ! python3 -m pip install --quiet mitsuba; then
        say "peers: pip install mitsuba FAILED: Mitsuba will be skipped"
    fi
}

if [[ "${1:-}" == "--install" ]]; then
    install_peers
elif [[ $# -gt 0 ]]; then
    say "usage: bench/peers.sh [--install]"
    exit 2
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/hilight-peers.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

# Seconds (wall clock) that a command takes; its output goes to $WORK/log.
seconds() {
    local start end
    start=$(date +%s.%N)
    "$@" >>"$WORK/log" 2>&1
    end=$(date +%s.%N)
    python3 -c "print(f'{$end - $start:.3f}')"
}

say "== building hilight (release)"
cargo build --release --quiet
HILIGHT="$ROOT/target/release/hilight"

# The frame count, resolution and light keys are read from the timeline so
# that the peers render exactly its orbit.
read -r FRAMES WIDTH HEIGHT VIEW AZ0 AZ1 EL MODELS < <(python3 - "$TIMELINE" <<'EOF'
import json, sys
t = json.load(open(sys.argv[1]))
keys = t["lights"][0]["keys"]
assert len(keys) == 2 and keys[0]["elevation"] == keys[1]["elevation"], "one linear orbit"
print(t["frames"], *t["resolution"], t["camera"]["height"],
      keys[0]["azimuth"], keys[1]["azimuth"], keys[0]["elevation"], len(t["models"]))
EOF
)

# The same timeline with Torrance-Sparrow only: hilight per model-frame
# measured directly rather than divided out of the 4-model run.
ONE_MODEL="$WORK/bench-orbit-one-model.json"
python3 - "$TIMELINE" "$ONE_MODEL" <<'EOF'
import json, sys
t = json.load(open(sys.argv[1]))
t["models"] = ["torrance-sparrow"]
t["name"] = "bench-orbit-one-model"
json.dump(t, open(sys.argv[2], "w"))
EOF

say "== hilight: $FRAMES frames, ${WIDTH}x$HEIGHT, $MODELS models, EXR + PNG"
"$HILIGHT" render "$TIMELINE" --out "$WORK/warm" --force --quiet >/dev/null # page in the binary
H_ALL=$(seconds "$HILIGHT" render "$TIMELINE" --out "$WORK/hilight" --force --quiet)
say "== hilight: one model"
H_ONE=$(seconds "$HILIGHT" render "$ONE_MODEL" --out "$WORK/hilight-one" --force --quiet)

# ------------------------------------------------------------------ Mitsuba
M_ALL=""
MITSUBA_PY="$WORK/mitsuba_orbit.py"
cat >"$MITSUBA_PY" <<'EOF'
"""The bench orbit in Mitsuba 3: scene loaded once, the directional emitter
turned between frames through mi.traverse, one EXR per frame."""
import math, sys, time
import drjit as dr
import mitsuba as mi

variant, out, frames, width, height, view, az0, az1, el = sys.argv[1:]
frames, width, height = int(frames), int(width), int(height)
view, az0, az1, el = float(view), float(az0), float(az1), math.radians(float(el))
mi.set_variant(variant)
T = mi.ScalarTransform4f

def light(frame):
    """Unit vector towards the light, as hilight's track: camera on +z, right +x, up +y."""
    az = math.radians(az0 + (az1 - az0) * (frame - 1) / max(frames - 1, 1))
    return [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]

def towards(d):
    """A directional emitter's to_world: it emits along its local +z."""
    up = [0, 1, 0] if abs(d[1]) < 0.99 else [1, 0, 0]
    return T().look_at(origin=[0, 0, 0], target=d, up=up)

start = time.perf_counter()
scene = mi.load_dict({
    "type": "scene",
    "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
    "sensor": {
        "type": "orthographic",
        # The orthographic sensor sees [-1, 1]²; the scale makes it `view` tall.
        "to_world": T().look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0])
        @ T().scale([view / 2, view / 2, 1]),
        "sampler": {"type": "stratified", "sample_count": 1, "jitter": False},
        "film": {"type": "hdrfilm", "width": width, "height": height,
                 "rfilter": {"type": "box"}},
    },
    "sphere": {"type": "sphere", "radius": 1.0,
               "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.35}},
    "light": {"type": "directional", "irradiance": 1.0,
              "to_world": towards([-c for c in light(1)])},
})
params = mi.traverse(scene)
key = "light.to_world"
loaded = time.perf_counter()
render_s = 0.0
for frame in range(1, frames + 1):
    params[key] = towards([-c for c in light(frame)])
    params.update()
    t0 = time.perf_counter()
    image = mi.render(scene, spp=1)
    dr.eval(image)  # the JIT variants are lazy: launch the kernel here
    dr.sync_thread()
    render_s += time.perf_counter() - t0
    mi.util.write_bitmap(f"{out}/orbit.{frame:04d}.exr", image)
done = time.perf_counter()
print(f"{done - start:.3f} {loaded - start:.3f} {render_s:.3f}")
EOF

if python3 -c "import mitsuba as mi; mi.set_variant('$MITSUBA_VARIANT')" >/dev/null 2>&1; then
    say "== Mitsuba 3 ($MITSUBA_VARIANT): $FRAMES frames, one model, EXR"
    mkdir -p "$WORK/mitsuba"
    # Mitsuba's JIT keeps a kernel cache in ~/.drjit: a first run fills it.
    python3 "$MITSUBA_PY" "$MITSUBA_VARIANT" "$WORK/mitsuba" 1 "$WIDTH" "$HEIGHT" "$VIEW" "$AZ0" "$AZ1" "$EL" >/dev/null
    start=$(date +%s.%N)
    read -r M_INNER M_LOAD M_RENDER < <(python3 "$MITSUBA_PY" "$MITSUBA_VARIANT" "$WORK/mitsuba" \
        "$FRAMES" "$WIDTH" "$HEIGHT" "$VIEW" "$AZ0" "$AZ1" "$EL")
    end=$(date +%s.%N)
    M_ALL=$(python3 -c "print(f'{$end - $start:.3f}')")
    say "   Mitsuba: ${M_ALL} s with Python start-up; inside: ${M_INNER} s (load ${M_LOAD} s, mi.render ${M_RENDER} s)"
else
    say "== Mitsuba 3 SKIPPED: 'import mitsuba; set_variant($MITSUBA_VARIANT)' failed (run bench/peers.sh --install; the variant needs Debian's libllvm19)"
fi

# ------------------------------------------------------------------ POV-Ray
P_ALL=""
if command -v povray >/dev/null 2>&1; then
    say "== POV-Ray: $FRAMES frames, 2 threads, no antialiasing, PNG"
    mkdir -p "$WORK/povray"
    cat >"$WORK/povray/orbit.pov" <<EOF
// The bench orbit: clock runs 0..1 over the frames.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#declare Az = radians($AZ0 + ($AZ1 - $AZ0) * clock);
#declare El = radians($EL);
// POV-Ray is left-handed; the camera on -z looking at +z mirrors hilight's
// right-handed view on +z, so the light's x flips too.
#declare L = <cos(El) * sin(Az), sin(El), -cos(El) * cos(Az)>;
camera { orthographic location <0, 0, -5> look_at <0, 0, 0>
         right x * $VIEW up y * $VIEW }
light_source { 1000 * L color rgb 1 parallel point_at <0, 0, 0> }
sphere { <0, 0, 0>, 1
         pigment { color rgb 1 }
         finish { ambient 0.05 diffuse 0.6 specular 0.4 roughness 0.05 } }
EOF
    # -A: no antialiasing (+A0 is rejected and +A0.0 turns it ON).
    (cd "$WORK/povray" && P_ALL=$(seconds povray orbit.pov +W"$WIDTH" +H"$HEIGHT" -A +WT2 -D \
        +KFI1 +KFF"$FRAMES" +KI0 +KF1 +FN +Oorbit.png) && echo "$P_ALL" >"$WORK/povray.s") || true
    if [[ -s "$WORK/povray.s" ]] && [[ $(ls "$WORK/povray"/orbit*.png 2>/dev/null | wc -l) -eq "$FRAMES" ]]; then
        P_ALL=$(cat "$WORK/povray.s")
    else
        say "== POV-Ray FAILED (see below); skipped"
        tail -20 "$WORK/log" >&2
        P_ALL=""
    fi
else
    say "== POV-Ray SKIPPED: povray not on PATH (run bench/peers.sh --install)"
fi

# ------------------------------------------------------------------ report
python3 - "$FRAMES" "$MODELS" "$H_ALL" "$H_ONE" "$M_ALL" "$P_ALL" <<'EOF'
import sys
frames, models = int(sys.argv[1]), int(sys.argv[2])
h_all, h_one = float(sys.argv[3]), float(sys.argv[4])
peers = [("Mitsuba 3 llvm_ad_rgb", sys.argv[5]), ("POV-Ray 3.7", sys.argv[6])]
per_mf_all = h_all / (frames * models) * 1e3
per_mf_one = h_one / frames * 1e3
print(f"\n{frames} frames, end to end, output written; ms per model-frame (one model per frame for the peers)")
print(f"  hilight, {models} models: {h_all:7.3f} s  {per_mf_all:7.2f} ms/model-frame")
print(f"  hilight, 1 model:  {h_one:7.3f} s  {per_mf_one:7.2f} ms/model-frame")
for name, s in peers:
    if not s:
        print(f"  {name}: skipped (not installed or failed)")
        continue
    peer = float(s) / frames * 1e3
    print(f"  {name}: {float(s):7.3f} s  {peer:7.2f} ms/frame  "
          f"-> hilight is {peer / per_mf_all:5.1f}x faster per model-frame ({models} models), "
          f"{peer / per_mf_one:5.1f}x (1 model)")
EOF
