"""Benchmark (not a test): the thesis truck in MuJoCo beside truckride, in one run (issue 25).

The bench writes the MuJoCo model itself from truckride's own files (models/truck.urdf for
the bodies, their inertias and the guides; models/truck.toml for the force elements), with
MuJoCo's native springs: every element's extension spring-damper is a spatial tendon
between its two points (`stiffness`, `damping`, `springlength` at the design length), a
longitudinal rate is a horizontal tendon one metre long ending at the element's child
point, the axles' guides are slide (x, z) and hinge (roll) joints under the chassis and the
seats' a slide in the cabin; chassis and cabin are free. The road enters each tyre as the
force `k y + c y'` of a site actuator at its axle point, the tyre's tendon anchored where
its plate stands (the tyre is linear). The scene is the small symmetric bump (1 cm,
10 km/h) with the tyres bilateral: every law is linear there, as MuJoCo's springs are, and
nothing rolls or moves sideways (the lateral rates and the anti-roll bar are idle and left
out). MuJoCo runs without gravity and unloaded springs; truckride with gravity and preloads
(without their geometric stiffness, `preload_geometry = false`): the same motion about the
static equilibrium.

Printed: for each engine and step, the seat's vertical acceleration r.m.s. and the cabin
pitch r.m.s. against the engine's own converged run, and the real-time factor (truckride:
`truckride run --no-rrd`, process start included, best of three; MuJoCo: `mujoco.rollout`,
model compiled beforehand, best of three); the two converged runs against each other, on
the bump and in the linear limit (both on a hundredth of it, the responses scaled back),
each symmetric mode of truckride's linearised truck (`modes --no-preload-geometry`) against
MuJoCo's linearisation (central differences of its accelerations),
and each engine on the bump against its own linear limit (MuJoCo's springs are lines
between their points, which tilt as the cab moves over its mounts: a second-order term
truckride's bushings along the parent's axes do not have); and the step each engine needs
for 0.1 % on both channels, with its real-time factor.

    cargo build --release && pip install mujoco && python3 benches/mujoco_peer.py
"""
import json
import os
import pathlib
import subprocess
import tempfile
import time
import tomllib

import mujoco
import mujoco.rollout
import numpy as np

from mujoco_truck import mujoco_modes, origin_of, rms, urdf_model

root = pathlib.Path(__file__).resolve().parents[1]
target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
exe = str(target / "release" / "truckride")
work = pathlib.Path(tempfile.mkdtemp(prefix="truckride-mujoco-bench-"))
DURATION_S = 10.0
STEPS_S = [0.004, 0.002, 0.001, 0.0005, 0.00025]
CONVERGED_S = 0.0000625
TOLERANCE = 1e-3


def mjcf(truck_file):
    truck = tomllib.loads(truck_file.read_text())
    links, joints = urdf_model(truck_file.parent / truck["urdf"])
    guides = {c["link"]: c for c in truck.get("constraint", [])}
    body_xml = {}
    children = {}
    sites = {}

    def site(body, name, point):
        sites.setdefault(body, []).append((name, np.array(point) - (origin_of(body, joints) if body != "world" else 0)))
        return name

    def joints_of(link):
        j = joints[link]
        if link in guides:
            free = guides[link]["free"]
            xml = []
            for axis in free:
                kind, vec = {"x": ("slide", "1 0 0"), "y": ("slide", "0 1 0"), "z": ("slide", "0 0 1"),
                             "roll": ("hinge", "1 0 0"), "pitch": ("hinge", "0 1 0"), "yaw": ("hinge", "0 0 1")}[axis]
                xml.append(f'<joint name="{link}_{axis}" type="{kind}" axis="{vec}"/>')
            return j["parent"], xml
        if j["type"] == "floating":
            return "world", ["<freejoint/>"]
        if j["type"] == "prismatic":
            return j["parent"], [f'<joint name="{link}_slide" type="slide" axis="{" ".join(map(str, j["axis"]))}"/>']
        raise ValueError(f"{link}: joint type {j['type']} not written by this bench")

    dynamic = [name for name in links if not name.startswith("plate_")]
    for link in dynamic:
        parent, jx = joints_of(link)
        l = links[link]
        body_xml[link] = (parent, jx, l)
        children.setdefault(parent, []).append(link)

    tendons, actuators, inputs = [], [], []
    for e in truck["element"]:
        law, parent, child = e["law"], e["parent"], e["child"]
        if law not in ("spring_damper", "tyre"):
            continue  # the anti-roll bar: roll only, idle on the symmetric bump
        p, c = np.array(e["parent_point"]), np.array(e["child_point"])
        on_plate = parent.startswith("plate_")
        pb = "world" if on_plate else parent
        k, damping = e.get("k", 0.0), e.get("c", 0.0)
        if k or damping:
            a = site(pb, f"{e['name']}_p", p)
            b = site(child, f"{e['name']}_c", c)
            length = float(np.linalg.norm(c - p))
            tendons.append(f'<spatial name="{e["name"]}" stiffness="{k}" damping="{damping}" springlength="{length}">'
                           f'<site site="{a}"/><site site="{b}"/></spatial>')
            if on_plate:
                actuators.append(f'<general name="{e["name"]}_road" site="{b}" gear="0 0 1 0 0 0"/>')
                inputs.append((parent, k, damping))
        kx, cx = e.get("k_longitudinal", 0.0), e.get("c_longitudinal", 0.0)
        if kx or cx:
            a = site(pb, f"{e['name']}_xp", c - np.array([1.0, 0.0, 0.0]))
            b = site(child, f"{e['name']}_xc", c)
            tendons.append(f'<spatial name="{e["name"]}_x" stiffness="{kx}" damping="{cx}" springlength="1.0">'
                           f'<site site="{a}"/><site site="{b}"/></spatial>')

    def write(body, indent):
        parent, jx, l = body_xml[body]
        pos = origin_of(body, joints) - (origin_of(parent, joints) if parent != "world" else 0)
        i = l["inertia"]
        out = [f'{indent}<body name="{body}" pos="{pos[0]} {pos[1]} {pos[2]}">']
        out += [indent + "  " + x for x in jx]
        out.append(f'{indent}  <inertial pos="{" ".join(map(str, l["cg"]))}" mass="{l["mass"]}" '
                   f'fullinertia="{i[0]} {i[1]} {i[2]} {i[3]} {i[4]} {i[5]}"/>')
        for name, s in sites.get(body, []):
            out.append(f'{indent}  <site name="{name}" pos="{s[0]} {s[1]} {s[2]}"/>')
        for ch in children.get(body, []):
            out += write(ch, indent + "  ")
        out.append(f"{indent}</body>")
        return out

    world = [f'    <site name="{n}" pos="{s[0]} {s[1]} {s[2]}"/>' for n, s in sites.get("world", [])]
    for top in children.get("world", []):
        world += write(top, "    ")
    xml = "\n".join([
        '<mujoco model="truckride thesis truck">',
        '  <option gravity="0 0 0" timestep="0.002" integrator="Euler"/>',
        '  <worldbody>', *world, '  </worldbody>',
        '  <tendon>', *["    " + t for t in tendons], '  </tendon>',
        '  <actuator>', *["    " + a for a in actuators], '  </actuator>',
        '  <sensor><accelerometer name="seat" site="seat_driver_c"/>'
        '<framequat name="cabin" objtype="body" objname="cabin"/></sensor>',
        '</mujoco>'])
    return xml, inputs


def truckride_scene(step_s, scale=1.0):
    text = SCENE_TEXT
    text = text.replace(f"height_m = {BUMP['height_m']}", f"height_m = {BUMP['height_m'] * scale}")
    text = text.replace("time_step_s = 0.002", f"time_step_s = {step_s}")
    text = text.replace("output_rate_hz = 500.0", f"output_rate_hz = {min(500.0, 1.0 / step_s)}")
    text = text.replace("[multibody]\n", "[multibody]\ntyre_lift_off = false\n")
    path = work / f"small-{step_s}-{scale}.toml"
    path.write_text(f'truck = "{root / "models/truck.toml"}"\n' + text)
    return path


def truckride_run(step_s, repeats=0, scale=1.0):
    """The run's series (from its CSV; on the bump scaled by `scale`, the responses scaled
    back), and, with `repeats`, the best wall time of that many runs that write no file (the
    CSV's formatting is not the step's cost)."""
    path, csv = truckride_scene(step_s, scale), work / f"tr-{step_s}-{scale}.csv"
    args = [exe, "run", str(path), "--model", "multibody", "--no-rrd", "--json"]
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        best = min(best or 1e9, time.perf_counter() - t0)
    subprocess.run(args + ["--csv", str(csv)], check=True, capture_output=True)
    d = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    seat, pitch = d["multibody.seat.acceleration_m_s2"] / scale, d["multibody.cabin_pitch.angle_rad"] / scale
    return best, d["time_s"], seat, pitch, d


SCENE_TEXT = (root / "scenes/bump-small-symmetric.toml").read_text()
SCENE = tomllib.loads(SCENE_TEXT)
BUMP = SCENE["excitation"][0]
JOINTS = urdf_model(root / "models/truck.urdf")[1]


def plate_motion(plate, t):
    """The bump under `plate` at times `t`: displacement (m) and velocity (m/s). The rear
    plates meet it one wheelbase later (their axle's x behind the front's)."""
    speed = BUMP["speed_kmh"] / 3.6
    delay = (origin_of("front_axle", JOINTS)[0] - origin_of(plate, JOINTS)[0]) / speed
    length, height = BUMP["length_m"], BUMP["height_m"]
    x = (t - BUMP["start_s"] - delay) * speed
    on = (x >= 0) & (x <= length)
    y = np.where(on, 0.5 * height * (1 - np.cos(2 * np.pi * x / length)), 0.0)
    v = np.where(on, 0.5 * height * 2 * np.pi / length * speed * np.sin(2 * np.pi * x / length), 0.0)
    return y, v


def mujoco_run(xml, inputs, step_s, integrator, repeats=1, scale=1.0):
    model = mujoco.MjModel.from_xml_string(xml.replace('timestep="0.002" integrator="Euler"',
                                                       f'timestep="{step_s}" integrator="{integrator}"'))
    data = mujoco.MjData(model)
    n = int(round(DURATION_S / step_s)) + 1
    t = np.arange(n) * step_s
    control = np.zeros((n, model.nu))
    for j, (plate, k, c) in enumerate(inputs):
        y, v = plate_motion(plate, t)
        control[:, j] = scale * (k * y + c * v)
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        _, sensors = mujoco.rollout.rollout(model, data, state0, control[None, :, :])
        best = min(best or 1e9, time.perf_counter() - t0)
    sensors = sensors[0]
    q = sensors[:, 3:7]
    pitch = -2.0 * np.arctan2(q[:, 2], q[:, 0])  # truckride's sign: positive lifts the front
    return best, t, sensors[:, 2] / scale, pitch / scale


def truckride_modes():
    """truckride's linearised 3D truck without the preloads' geometric stiffness, as the
    scene runs it: (name, undamped Hz, damping ratio) per mode."""
    out = subprocess.run([exe, "modes", "--truck", str(root / "models/truck.toml"), "--scenario",
                          str(SCENE["scenario"]),
                          "--model", "multibody", "--no-preload-geometry", "--json"],
                         check=True, capture_output=True, text=True)
    return [(m["name"], m["undamped_hz"], m["damping_ratio"]) for m in json.loads(out.stdout)["modes"]]


# The bench leaves out the lateral rates and the anti-roll bar, idle on the symmetric bump:
# only the symmetric modes are the same truck's.
ANTISYMMETRIC = ("lateral", "roll", "yaw", "antiphase", "tramp")


def at(t_ref, x_ref, t):
    return np.interp(t, t_ref, x_ref)


def compare(t, seat, pitch, ref):
    t_r, seat_r, pitch_r = ref
    return (rms(seat) / rms(at(t_r, seat_r, t)) - 1.0, rms(pitch) / rms(at(t_r, pitch_r, t)) - 1.0)


xml, inputs = mjcf(root / "models/truck.toml")
(work / "truck.xml").write_text(xml)

# The input: the bench's bump against the plates truckride moved.
_, t2, _, _, d2 = truckride_run(0.002)
input_error = max(
    np.abs(plate_motion(p, t2)[0] - d2[f"multibody.plate.{p[len('plate_'):]}.displacement_m"]).max()
    for p in ("plate_front_left", "plate_rear_left"))

_, t_tr, seat_tr, pitch_tr, _ = truckride_run(0.000125)
ref_tr = (t_tr, seat_tr, pitch_tr)
_, t_mj, seat_mj, pitch_mj = mujoco_run(xml, inputs, CONVERGED_S, "RK4")
ref_mj = (t_mj, seat_mj, pitch_mj)
between = compare(t_tr, seat_tr, pitch_tr, ref_mj)

# The linear models: each symmetric mode of truckride's against the nearest of MuJoCo's.
mj_modes = mujoco_modes(xml)
mode_rows = []
for name, hz, zeta in truckride_modes():
    if any(w in name for w in ANTISYMMETRIC):
        continue
    mhz, mzeta = min(mj_modes, key=lambda m: abs(m[0] / hz - 1) + abs(m[1] - zeta))
    mode_rows.append({"mode": name, "truckride_hz": hz, "mujoco_hz": mhz,
                      "frequency_difference": mhz / hz - 1, "damping_ratio_difference": mzeta - zeta})
worst_mode = max(mode_rows, key=lambda r: abs(r["frequency_difference"]))

# The linear limit: both engines on a hundredth of the bump, their responses scaled back.
# MuJoCo's springs are lines between their two points, truckride's act along the parent's
# axes at the child point (bushings): the two part at second order in the motion (a line
# tilts as the cab moves fore and aft over its mounts), in proportion to the bump's height.
LIMIT = 0.01
_, t_trl, seat_trl, pitch_trl, _ = truckride_run(0.000125, scale=LIMIT)
_, t_mjl, seat_mjl, pitch_mjl = mujoco_run(xml, inputs, CONVERGED_S, "RK4", scale=LIMIT)
in_the_limit = compare(t_trl, seat_trl, pitch_trl, (t_mjl, seat_mjl, pitch_mjl))
mujoco_geometry = compare(t_mj, seat_mj, pitch_mj, (t_mjl, seat_mjl, pitch_mjl))
truckride_geometry = compare(t_tr, seat_tr, pitch_tr, (t_trl, seat_trl, pitch_trl))

rows = []
for step in STEPS_S:
    try:
        wall, t, seat, pitch, _ = truckride_run(step, repeats=3)
        e = compare(t, seat, pitch, ref_tr)
        rows.append(("truckride", "symplectic Euler", step, DURATION_S / wall, e))
    except subprocess.CalledProcessError as err:
        rows.append(("truckride", "symplectic Euler", step, None, err.stderr.decode().strip().splitlines()[-1]))
    for integrator in ("Euler", "implicitfast", "RK4"):
        wall, t, seat, pitch = mujoco_run(xml, inputs, step, integrator, repeats=3)
        rows.append(("MuJoCo", integrator, step, DURATION_S / wall, compare(t, seat, pitch, ref_mj)))

print(f"input: the bench's bump against truckride's plates, largest difference {input_error:.2e} m")
print(f"converged runs (truckride 0.125 ms against MuJoCo RK4 {CONVERGED_S * 1e3:g} ms): "
      f"seat r.m.s. {100 * between[0]:+.4f} %, cabin pitch r.m.s. {100 * between[1]:+.4f} %")
print(f"linear models: {len(mode_rows)} symmetric modes, the largest frequency difference "
      f"{worst_mode['frequency_difference']:+.2e} ({worst_mode['mode']}, {worst_mode['truckride_hz']:.6f} Hz), "
      f"damping ratios within {max(abs(r['damping_ratio_difference']) for r in mode_rows):.1e}")
print(f"linear limit (both on {LIMIT:g} of the bump, scaled back): seat r.m.s. {100 * in_the_limit[0]:+.4f} %, "
      f"cabin pitch r.m.s. {100 * in_the_limit[1]:+.4f} %")
print(f"each engine on the bump against its own linear limit: MuJoCo (line springs) seat {100 * mujoco_geometry[0]:+.4f} %, "
      f"pitch {100 * mujoco_geometry[1]:+.4f} %; truckride (bushings) seat {100 * truckride_geometry[0]:+.4f} %, "
      f"pitch {100 * truckride_geometry[1]:+.4f} %")
print(f"{'engine':<10} {'integrator':<17} {'step ms':>8} {'x real time':>12} {'seat r.m.s.':>12} {'pitch r.m.s.':>13}")
report = []
for engine, integrator, step, rtf, e in rows:
    if rtf is None:
        print(f"{engine:<10} {integrator:<17} {step * 1e3:8.3g}   refused: {e}")
        report.append({"engine": engine, "integrator": integrator, "step_s": step, "refused": e})
        continue
    print(f"{engine:<10} {integrator:<17} {step * 1e3:8.3g} {rtf:12.0f} {100 * e[0]:+11.4f}% {100 * e[1]:+12.4f}%")
    report.append({"engine": engine, "integrator": integrator, "step_s": step, "real_time_factor": rtf,
                   "seat_rms_difference": e[0], "cabin_pitch_rms_difference": e[1]})
print(f"the largest step within {100 * TOLERANCE:g} % on both channels, and its speed:")
for engine, integrator in sorted({(r[0], r[1]) for r in rows}):
    ok = [r for r in rows if r[0] == engine and r[1] == integrator and r[3] is not None
          and abs(r[4][0]) < TOLERANCE and abs(r[4][1]) < TOLERANCE]
    if ok:
        best = max(ok, key=lambda r: r[2])
        print(f"  {engine:<10} {integrator:<17} {best[2] * 1e3:g} ms, {best[3]:.0f}x real time")
    else:
        print(f"  {engine:<10} {integrator:<17} none of {', '.join(f'{s * 1e3:g}' for s in STEPS_S)} ms")
# Issue 38's figure: each engine's real-time factor at the step it needs for 0.1 % on both
# channels (its fastest integrator that meets it), and their ratio.
fastest = {}
for engine, integrator, step, rtf, e in rows:
    if rtf is not None and abs(e[0]) < TOLERANCE and abs(e[1]) < TOLERANCE:
        if rtf > fastest.get(engine, (0.0, None, None))[0]:
            fastest[engine] = (rtf, integrator, step)
if "truckride" in fastest and "MuJoCo" in fastest:
    (tr, tri, trs), (mj, mji, mjs) = fastest["truckride"], fastest["MuJoCo"]
    print(f"at 0.1 %: truckride {tr:.0f}x real time ({tri}, {trs * 1e3:g} ms), MuJoCo {mj:.0f}x ({mji}, "
          f"{mjs * 1e3:g} ms): truckride at {tr / mj:.2f} of MuJoCo's speed")
print(json.dumps({"input_error_m": input_error, "converged_difference": between,
                  "modes": mode_rows, "linear_limit_difference": in_the_limit, "mujoco_against_its_linear_limit": mujoco_geometry,
                  "truckride_against_its_linear_limit": truckride_geometry, "runs": report}))
