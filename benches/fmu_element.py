"""Benchmark (not a test): the cost of one `fmu` force element per physics step, a native
FMU (Rust, benches/native-damper/) and a pythonfmu one (models/fmu/skyhook_damper.py),
against the built-in `skyhook` law, on the thesis bump for 20 s at 2 ms (10 000 steps)
with the skyhook in the rear cab mounts and the seats (models/truck-skyhook.toml: 4
elements; the scene's scenario 1 left out: it sets the passive dampings). Each truck runs `truckride run --model multibody --no-rrd` for 20 s and 10 s,
best of three; the cost per step is the slope between the two (process start and the
FMUs' loading cancel), per element.

    cargo build --release && python3 -m pip install pythonfmu && python3 benches/fmu_element.py
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

root = pathlib.Path(__file__).resolve().parents[1]
target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
exe = target / "release" / "truckride"
work = pathlib.Path(tempfile.mkdtemp(prefix="truckride-fmu-element-bench-"))
shutil.copytree(root / "models", work / "models")

# The native FMU: the bench crate's library with its model description.
subprocess.run(["cargo", "build", "--release", "-q", "-p", "truckride-native-damper"], cwd=root, check=True)
variables = [
    ("rate_m_s", "input", None), ("child_velocity_m_s", "input", None),
    ("c_sky", "parameter", 4000.0), ("c_min", "parameter", 300.0), ("c_max", "parameter", 6000.0),
    ("on_off", "parameter", 0.0), ("force_max_n", "parameter", 1.0e12), ("force_n", "output", None),
]
scalars = "\n".join(
    f'    <ScalarVariable name="{n}" valueReference="{i}" causality="{c}"'
    + (' variability="tunable"' if c == "parameter" else "")
    + ">"
    + (f'<Real start="{s}"/>' if s is not None else ("<Real/>" if c == "output" else '<Real start="0"/>'))
    + "</ScalarVariable>"
    for i, (n, c, s) in enumerate(variables)
)
description = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SkyhookDamperNative" guid="native-skyhook">
  <CoSimulation modelIdentifier="SkyhookDamperNative"/>
  <ModelVariables>
{scalars}
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="8"/></Outputs></ModelStructure>
</fmiModelDescription>
"""
native = work / "models" / "fmu" / "skyhook_damper_native.fmu"
native.parent.mkdir(exist_ok=True)
with zipfile.ZipFile(native, "w") as z:
    z.writestr("modelDescription.xml", description)
    z.write(target / "release" / "libSkyhookDamperNative.so", "binaries/linux64/SkyhookDamperNative.so")
subprocess.run([sys.executable, str(root / "models" / "fmu" / "build.py"), str(work / "models" / "fmu")], check=True, stdout=subprocess.DEVNULL)

fmu_truck = (work / "models" / "truck-skyhook-fmu.toml").read_text()
(work / "models" / "truck-skyhook-native.toml").write_text(
    fmu_truck.replace("fmu/skyhook_damper.fmu", "fmu/skyhook_damper_native.fmu")
)
trucks = {
    "built-in skyhook law": "truck-skyhook.toml",
    "native FMU (Rust)": "truck-skyhook-native.toml",
    "pythonfmu FMU": "truck-skyhook-fmu.toml",
}
scene_text = (root / "scenes" / "bump-10kmh.toml").read_text()


def seconds(truck, duration_s):
    # Scenario 1 sets the passive dampings the skyhook elements do not have.
    lines = [
        f"duration_s = {duration_s}" if l.startswith("duration_s") else l
        for l in scene_text.splitlines()
        if not l.startswith("scenario")
    ]
    scene = work / f"bump-{duration_s}s.toml"
    scene.write_text("\n".join(lines) + "\n")
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        out = subprocess.run(
            [str(exe), "run", str(scene), "--truck", str(work / "models" / truck), "--model", "multibody",
             "--no-rrd", "--json"], check=True, capture_output=True, text=True)
        best = min(best, time.perf_counter() - t0)
    a_w = json.loads(out.stdout)["models"]["multibody"]["seat"]["axes"]["z"]["a_w_m_s2"]
    return best, a_w


dt, elements = 0.002, 4
rows = {}
for name, truck in trucks.items():
    (t20, a_w), (t10, _) = seconds(truck, 20.0), seconds(truck, 10.0)
    rows[name] = {"run_20s_s": t20, "per_step_us": (t20 - t10) / (10.0 / dt) * 1e6, "seat_a_w_m_s2": a_w}
base = rows["built-in skyhook law"]["per_step_us"]
print(f"thesis bump, 20 s at {dt * 1e3:.0f} ms (10 000 steps), skyhook in {elements} elements, multibody, no recording")
print(f"{'controller':<24} {'run 20 s, s':>12} {'step, us':>10} {'per element per step, us':>26} {'seat a_w, m/s^2':>16}")
for name, r in rows.items():
    r["per_element_per_step_us"] = (r["per_step_us"] - base) / elements
    print(f"{name:<24} {r['run_20s_s']:>12.3f} {r['per_step_us']:>10.2f} {r['per_element_per_step_us']:>26.2f} {r['seat_a_w_m_s2']:>16.6f}")
print(json.dumps(rows))
