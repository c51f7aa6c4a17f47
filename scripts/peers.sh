#!/usr/bin/env bash
# Speed against the peers, measured in one run on this machine, end to end
# with the files written, on two 48-frame orbits of a directional light:
#
#   sphere  sequences/bench-orbit.json   hilight, Mitsuba 3 (llvm_ad_rgb), POV-Ray 3.7
#   teapot  sequences/teapot-orbit.json  hilight, Mitsuba 3 (llvm_ad_rgb)
#
# and prints hilight's time per model-frame against each peer's per frame,
# as a Markdown table (docs/speed.md, "Against the peers").
#
#   scripts/peers.sh              compare (peers that are not installed are skipped)
#   scripts/peers.sh --install    install the peers first (root: apt-get, pip), then compare
#
# The teapot is given to Mitsuba as an OBJ: the 32 patches of
# assets/teapot.bpt tessellated 50×50 a patch by hilight's own patch
# evaluator (`cargo run --release --example tessellate`), 160 000 triangles
# whose vertex normals are the patches' S_u × S_v, under the timeline's
# transform, with a two-sided rough plastic (Mitsuba's BSDFs are one-sided:
# the teapot's inward-facing patches would render black) and shadows, as
# hilight traces them. POV-Ray renders the sphere only.
#
# Not part of the test suite. Needs python3; hilight is built here with
# `cargo build --release`. Timings are wall-clock, one run each; ratios
# from one run on one machine, not a benchmark suite. On a shared machine
# run it under `timeout 600`: the script has no timeout of its own.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
MITSUBA_VARIANT=llvm_ad_rgb
TEAPOT_CELLS=50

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
    say "usage: scripts/peers.sh [--install]"
    exit 2
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/hilight-peers.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
RESULTS="$WORK/results.tsv" # workload, renderer, models, seconds

# Seconds (wall clock) that a command takes; its output goes to $WORK/log.
seconds() {
    local start end
    start=$(date +%s.%N)
    "$@" >>"$WORK/log" 2>&1
    end=$(date +%s.%N)
    python3 -c "print(f'{$end - $start:.3f}')"
}

say "== building hilight (release) and the tessellator"
cargo build --release --quiet
cargo build --release --quiet --example tessellate
HILIGHT="$ROOT/target/release/hilight"
"$ROOT/target/release/examples/tessellate" "$ROOT/assets/teapot.bpt" "$TEAPOT_CELLS" "$WORK/teapot.obj"

# ------------------------------------------------------------------ hilight
# The timeline's models (4) and Torrance-Sparrow only, for a
# per-model-frame figure measured directly as well as divided out. Both
# write the frames only, EXR and PNG, as the peers write theirs and as
# bench-orbit.json does: the teapot's timeline also makes a comparison grid
# a frame, their movie, the differences plot and the viewer, which no peer
# makes (together 0.4 of that render's wall time; docs/speed.md).
hilight_runs() {
    local name=$1 timeline=$2
    local all="$WORK/$name-frames.json" one="$WORK/$name-one-model.json"
    local adaptive="$WORK/$name-adaptive.json"
    python3 - "$timeline" "$all" "$one" "$adaptive" <<'EOF'
import json, sys
t = json.load(open(sys.argv[1]))
t["output"].update(movie=False, viewer=False)
json.dump(t, open(sys.argv[2], "w"))
# A timeline that names its samples, as it would be without them: the
# adaptive default (issue 15), whose speed is held to the same targets.
if "samples" in t and t["samples"] != 1:
    a = dict(t, name=t["name"] + "-adaptive")
    del a["samples"]
    json.dump(a, open(sys.argv[4], "w"))
t["models"] = ["torrance-sparrow"]
t["name"] += "-one-model"
json.dump(t, open(sys.argv[3], "w"))
EOF
    timeline=$all
    local models
    models=$(python3 -c "import json, sys; print(len(json.load(open(sys.argv[1]))['models']))" "$timeline")
    say "== hilight, $name: $models models, EXR + PNG"
    "$HILIGHT" render "$timeline" --out "$WORK/warm" --force --quiet >/dev/null # page in the binary
    printf '%s\thilight\t%s\t%s\n' "$name" "$models" \
        "$(seconds "$HILIGHT" render "$timeline" --out "$WORK/hilight-$name" --force --quiet)" >>"$RESULTS"
    say "== hilight, $name: one model"
    printf '%s\thilight\t1\t%s\n' "$name" \
        "$(seconds "$HILIGHT" render "$one" --out "$WORK/hilight-$name-one" --force --quiet)" >>"$RESULTS"
    if [[ -f "$adaptive" ]]; then
        say "== hilight, $name: $models models, adaptive sampling (the timeline without samples)"
        printf '%s\thilight, adaptive\t%s\t%s\n' "$name" "$models" \
            "$(seconds "$HILIGHT" render "$adaptive" --out "$WORK/hilight-$name-adaptive" --force --quiet)" >>"$RESULTS"
    fi
}

# ------------------------------------------------------------------ Mitsuba
MITSUBA_PY="$WORK/mitsuba_orbit.py"
cat >"$MITSUBA_PY" <<'EOF'
"""A hilight orbit timeline in Mitsuba 3: its orthographic camera, its one
object (a sphere, or patches given as an OBJ), its first directional
light's linear azimuth/elevation keys; scene loaded once, the emitter
turned between frames through mi.traverse, one EXR per frame."""
import json, math, sys, time
import drjit as dr
import mitsuba as mi

variant, timeline, out, frames, obj = sys.argv[1:]
t = json.load(open(timeline))
frames = int(frames) or t["frames"]
width, height = t["resolution"]
spp = t.get("samples", 1)
mi.set_variant(variant)
T = mi.ScalarTransform4f

def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

camera = t["camera"]
assert camera["type"] == "orthographic", "an orthographic camera"
eye, target, up = camera["eye"], camera["target"], camera["up"]
# hilight's camera basis (scene::Camera::basis).
forward = unit([b - a for a, b in zip(eye, target)])
right = unit(cross(forward, up))
upward = cross(right, forward)
keys = t["lights"][0]["keys"]
assert len(keys) == 2 and keys[0]["elevation"] == keys[1]["elevation"], "one linear orbit"
az0, az1 = keys[0]["azimuth"], keys[1]["azimuth"]
el = math.radians(keys[0]["elevation"])

def light(frame):
    """Unit vector towards the light (scene::track::angles_to_vector)."""
    az = math.radians(az0 + (az1 - az0) * (frame - 1) / max(t["frames"] - 1, 1))
    return [math.cos(el) * (math.cos(az) * -f + math.sin(az) * r) + math.sin(el) * u
            for f, r, u in zip(forward, right, upward)]

def towards(d):
    """A directional emitter's to_world: it emits along its local +z."""
    up = [0, 1, 0] if abs(d[1]) < 0.99 else [1, 0, 0]
    return T().look_at(origin=[0, 0, 0], target=d, up=up)

def transform(spec):
    """hilight's p -> translate + Rz·Ry·Rx·(scale ⊙ p)."""
    scale = spec.get("scale", 1)
    scale = [scale] * 3 if isinstance(scale, (int, float)) else scale
    rx, ry, rz = spec.get("rotate", [0, 0, 0])
    return (T().translate(spec.get("translate", [0, 0, 0]))
            @ T().rotate([0, 0, 1], rz) @ T().rotate([0, 1, 0], ry) @ T().rotate([1, 0, 0], rx)
            @ T().scale(scale))

rough = {"type": "roughplastic", "distribution": "ggx", "alpha": 0.35}
shape = t["objects"][0]
if shape["type"] == "sphere":
    geometry = {"type": "sphere", "center": shape["center"], "radius": shape["radius"], "bsdf": rough}
elif shape["type"] == "bezier":
    geometry = {"type": "obj", "filename": obj, "to_world": transform(shape.get("transform", {})),
                "bsdf": {"type": "twosided", "bsdf": rough}}
else:
    raise SystemExit(f"no Mitsuba counterpart for a {shape['type']}")

start = time.perf_counter()
view = camera["height"]
scene = mi.load_dict({
    "type": "scene",
    "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
    "sensor": {
        "type": "orthographic",
        # The orthographic sensor sees [-1, 1]²; the scale makes it `view` tall.
        "to_world": T().look_at(origin=eye, target=target, up=up) @ T().scale([view / 2, view / 2, 1]),
        "sampler": {"type": "stratified", "sample_count": spp, "jitter": spp > 1},
        "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}},
    },
    "object": geometry,
    "light": {"type": "directional", "irradiance": 1.0, "to_world": towards([-c for c in light(1)])},
})
params = mi.traverse(scene)
loaded = time.perf_counter()
render_s = 0.0
for frame in range(1, frames + 1):
    params["light.to_world"] = towards([-c for c in light(frame)])
    params.update()
    t0 = time.perf_counter()
    image = mi.render(scene, spp=spp)
    dr.eval(image)  # the JIT variants are lazy: launch the kernel here
    dr.sync_thread()
    render_s += time.perf_counter() - t0
    mi.util.write_bitmap(f"{out}/orbit.{frame:04d}.exr", image)
done = time.perf_counter()
print(f"{done - start:.3f} {loaded - start:.3f} {render_s:.3f}")
EOF

mitsuba_run() {
    local name=$1 timeline=$2
    say "== Mitsuba 3 ($MITSUBA_VARIANT), $name: one model, EXR"
    mkdir -p "$WORK/mitsuba-$name"
    # Mitsuba's JIT keeps a kernel cache in ~/.drjit: a first 1-frame run fills it.
    python3 "$MITSUBA_PY" "$MITSUBA_VARIANT" "$timeline" "$WORK/mitsuba-$name" 1 "$WORK/teapot.obj" >/dev/null
    local start end inner load render
    start=$(date +%s.%N)
    read -r inner load render < <(python3 "$MITSUBA_PY" "$MITSUBA_VARIANT" "$timeline" \
        "$WORK/mitsuba-$name" 0 "$WORK/teapot.obj")
    end=$(date +%s.%N)
    local total
    total=$(python3 -c "print(f'{$end - $start:.3f}')")
    say "   Mitsuba: $total s with Python start-up; inside: $inner s (load $load s, mi.render $render s)"
    printf '%s\tMitsuba 3 %s\t1\t%s\n' "$name" "$MITSUBA_VARIANT" "$total" >>"$RESULTS"
}

# ------------------------------------------------------------------ POV-Ray
povray_run() {
    local timeline=$1
    read -r FRAMES WIDTH HEIGHT VIEW AZ0 AZ1 EL < <(python3 - "$timeline" <<'EOF'
import json, sys
t = json.load(open(sys.argv[1]))
keys = t["lights"][0]["keys"]
print(t["frames"], *t["resolution"], t["camera"]["height"],
      keys[0]["azimuth"], keys[1]["azimuth"], keys[0]["elevation"])
EOF
    )
    say "== POV-Ray, sphere: $FRAMES frames, 2 threads, no antialiasing, PNG"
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
    local s
    # -A: no antialiasing (+A0 is rejected and +A0.0 turns it ON).
    if s=$(cd "$WORK/povray" && seconds povray orbit.pov +W"$WIDTH" +H"$HEIGHT" -A +WT2 -D \
        +KFI1 +KFF"$FRAMES" +KI0 +KF1 +FN +Oorbit.png) &&
        [[ $(ls "$WORK/povray"/orbit*.png 2>/dev/null | wc -l) -eq "$FRAMES" ]]; then
        printf 'sphere\tPOV-Ray 3.7\t1\t%s\n' "$s" >>"$RESULTS"
    else
        say "== POV-Ray FAILED (see below); skipped"
        tail -20 "$WORK/log" >&2
    fi
}

# ------------------------------------------------------------------ the run
HAVE_MITSUBA=false
if python3 -c "import mitsuba as mi; mi.set_variant('$MITSUBA_VARIANT')" >/dev/null 2>&1; then
    HAVE_MITSUBA=true
else
    say "== Mitsuba 3 SKIPPED: 'import mitsuba; set_variant($MITSUBA_VARIANT)' failed (run scripts/peers.sh --install; the variant needs Debian's libllvm19)"
fi
: >"$RESULTS"
for workload in "sphere sequences/bench-orbit.json" "teapot sequences/teapot-orbit.json"; do
    read -r name timeline <<<"$workload"
    hilight_runs "$name" "$ROOT/$timeline"
    if $HAVE_MITSUBA; then mitsuba_run "$name" "$ROOT/$timeline"; fi
done
if command -v povray >/dev/null 2>&1; then
    povray_run "$ROOT/sequences/bench-orbit.json"
else
    say "== POV-Ray SKIPPED: povray not on PATH (run scripts/peers.sh --install)"
fi

# ------------------------------------------------------------------ report
python3 - "$RESULTS" <<'EOF'
import sys
FRAMES = 48
rows = [line.rstrip("\n").split("\t") for line in open(sys.argv[1]) if line.strip()]
print(f"\n{FRAMES} frames a workload, end to end, output written; one run")
print("\n| workload | renderer | models | wall s | ms per model-frame | hilight (all models) is |")
print("|---|---|---|---|---|---|")
for workload in dict.fromkeys(r[0] for r in rows):
    mine = [r for r in rows if r[0] == workload]
    per = {(r[1], r[2]): float(r[3]) / (FRAMES * int(r[2])) * 1e3 for r in mine}
    hilight = next(ms for (renderer, models), ms in per.items() if renderer == "hilight" and models != "1")
    peers = {renderer: ms for (renderer, _), ms in per.items() if not renderer.startswith("hilight")}
    for _, renderer, models, s in mine:
        ms = per[(renderer, models)]
        if renderer == "hilight, adaptive":
            # The adaptive render against each peer's own time.
            ratio = ", ".join(f"{peer}: {p / ms:.1f}× faster" for peer, p in peers.items())
        elif renderer.startswith("hilight"):
            ratio = ""
        else:
            ratio = f"{ms / hilight:.1f}× faster"
        print(f"| {workload} | {renderer} | {models} | {float(s):.3f} | {ms:.2f} | {ratio} |")
EOF
