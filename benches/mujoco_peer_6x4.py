"""Benchmark (not a test): the 6x4 tractor in MuJoCo beside truckride, in one run (issue 34).

As `mujoco_peer.py` writes the thesis truck, this writes the 6x4 tractor
(models/tractor-6x4/) from truckride's own files: the URDF's bodies, inertias and joints
(the frame's torsion hinge, the seats' slides), the truck file's guides (each axle's
fore-aft, vertical and roll freedom under its frame part) and every force element as the
linear spring-damper truckride's linearised truck has for it at rest: its tangent
(`truckride laws` gives each law's), a MuJoCo spatial tendon one metre long per direction
ending at the element's child point (a bushing along the parent's axes there, as truckride's
elements are), with the law's rate and damping:

    spring_damper, tyre, air_spring   k, c per direction (the air spring's rate at its load)
    leaf_spring                       k + F_c / beta vertically (the stuck pack), c
    damper                            c = (c_rebound + c_compression) / 2 (its describing function)
    friction                          k = F_c / beta (the stuck seat)
    end_stop                          nothing (the gap is open at rest)
    torsion_bar                       k_roll, c_roll on the relative roll hinge

A free body a torsion bar holds to another (the cab on its anti-roll bar) is written as
that body's child with three slides and three hinges, so that its relative roll is a joint.
The plates enter each tyre as the force `k y + c y'` of a site actuator at its axle point.
MuJoCo runs without gravity and unloaded springs; truckride's linearised truck without the
preloads' geometric stiffness (`preload_geometry = false`): the same linear truck.

Printed: every mode of truckride's linearised truck (`modes --model multibody
--no-preload-geometry`, named) beside the nearest of MuJoCo's linearisation (central
differences of its accelerations); then the class C road at 60 km/h (the scene's plates,
20 s) through truckride's three models and MuJoCo at 2 ms (explicit Euler, implicitfast,
RK4): seat a_w (ISO 2631-1 W_k, `truckride comfort`), seat and cab pitch r.m.s. against
truckride's linearised run (exact in time), and each engine's real-time factor (truckride:
`truckride run --no-rrd`, process start and model building included, best of three; MuJoCo:
`mujoco.rollout`, model compiled beforehand, best of three).

    cargo build --release && pip install mujoco && python3 benches/mujoco_peer_6x4.py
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
work = pathlib.Path(tempfile.mkdtemp(prefix="truckride-mujoco-6x4-"))
TRUCK = root / "models/tractor-6x4/truck.toml"
SCENE = root / "scenes/tractor-6x4/iso8608-class-c-60kmh.toml"
STEP_S = 0.002
AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def tangent(e):
    """The element's linear rate and damping per direction (x, y, z) at rest, as
    truckride's laws give their tangents (without the preloads' geometric stiffness)."""
    law = e["law"]
    k = {"x": e.get("k_longitudinal", 0.0), "y": e.get("k_lateral", 0.0), "z": e.get("k", 0.0)}
    c = {"x": e.get("c_longitudinal", 0.0), "y": e.get("c_lateral", 0.0), "z": e.get("c", 0.0)}
    if law == "leaf_spring":
        k["z"] += e["friction_n"] / e["beta_m"]
    elif law == "damper":
        k = {"x": 0.0, "y": 0.0, "z": 0.0}
        c = {"x": 0.0, "y": 0.0, "z": 0.5 * (e["c_rebound"] + e["c_compression"])}
    elif law == "friction":
        k = {"x": 0.0, "y": 0.0, "z": e["friction_n"] / e["beta_m"]}
        c = {"x": 0.0, "y": 0.0, "z": 0.0}
    elif law == "end_stop":
        return None
    elif law not in ("spring_damper", "tyre", "air_spring"):
        raise ValueError(f"{e['name']}: law {law} not written by this bench")
    return k, c


def mjcf(truck_file):
    truck = tomllib.loads(truck_file.read_text())
    links, joints = urdf_model(truck_file.parent / truck["urdf"])
    guides = {c["link"]: c for c in truck.get("constraint", [])}
    bars = [e for e in truck["element"] if e["law"] == "torsion_bar"]
    stiff = {}  # joint name -> (stiffness, damping)
    # A free body a torsion bar holds to another body: that body's child, six joints.
    held = {e["child"]: e["parent"] for e in bars
            if joints[e["child"]]["type"] == "floating" and e["child"] not in guides}
    sites, tendons, actuators, inputs = {}, [], [], []

    def site(body, name, point):
        sites.setdefault(body, []).append((name, np.array(point) - origin_of(body, joints)))
        return name

    def joints_of(link):
        j = joints[link]
        if link in guides:
            kinds = {"x": ("slide", "1 0 0"), "y": ("slide", "0 1 0"), "z": ("slide", "0 0 1"),
                     "roll": ("hinge", "1 0 0"), "pitch": ("hinge", "0 1 0"), "yaw": ("hinge", "0 0 1")}
            return j["parent"], [(f"{link}_{a}", *kinds[a]) for a in guides[link]["free"]]
        if link in held:
            return held[link], [(f"{link}_{a}", kind, vec) for a, kind, vec in (
                ("x", "slide", "1 0 0"), ("y", "slide", "0 1 0"), ("z", "slide", "0 0 1"),
                ("roll", "hinge", "1 0 0"), ("pitch", "hinge", "0 1 0"), ("yaw", "hinge", "0 0 1"))]
        if j["type"] == "floating":
            return "world", None
        kind = {"prismatic": "slide", "revolute": "hinge"}[j["type"]]
        return j["parent"], [(f"{link}_joint", kind, " ".join(map(str, j["axis"])))]

    for e in bars:
        jname = f"{e['child']}_roll" if e["child"] in guides or e["child"] in held else f"{e['child']}_joint"
        stiff[jname] = (e["k_roll"], e.get("c_roll", 0.0))

    for e in truck["element"]:
        if e["law"] == "torsion_bar":
            continue
        t = tangent(e)
        if t is None:
            continue
        k, c = t
        point = np.array(e["child_point"])
        on_plate = e["parent"].startswith("plate_")
        parent = "world" if on_plate else e["parent"]
        for axis, unit in AXES.items():
            if not (k[axis] or c[axis]):
                continue
            a = site(parent, f"{e['name']}_{axis}p", point - unit)
            b = site(e["child"], f"{e['name']}_{axis}c", point)
            tendons.append(f'<spatial name="{e["name"]}_{axis}" stiffness="{k[axis]}" damping="{c[axis]}" '
                           f'springlength="1.0"><site site="{a}"/><site site="{b}"/></spatial>')
            if on_plate and axis == "z":
                actuators.append(f'<general name="{e["name"]}_road" site="{b}" gear="0 0 1 0 0 0"/>')
                inputs.append((e["parent"][len("plate_"):], k["z"], c["z"]))

    body_xml, children = {}, {}
    for link in links:
        if link.startswith("plate_"):
            continue
        parent, jx = joints_of(link)
        body_xml[link] = (parent, jx, links[link])
        children.setdefault(parent, []).append(link)

    def write(body, indent):
        parent, jx, l = body_xml[body]
        pos = origin_of(body, joints) - origin_of(parent, joints)
        i = l["inertia"]
        out = [f'{indent}<body name="{body}" pos="{pos[0]} {pos[1]} {pos[2]}">']
        if jx is None:
            out.append(f"{indent}  <freejoint/>")
        for name, kind, axis in jx or []:
            ks, cs = stiff.get(name, (0.0, 0.0))
            out.append(f'{indent}  <joint name="{name}" type="{kind}" axis="{axis}" stiffness="{ks}" damping="{cs}"/>')
        out.append(f'{indent}  <inertial pos="{" ".join(map(str, l["cg"]))}" mass="{l["mass"]}" '
                   f'fullinertia="{i[0]} {i[1]} {i[2]} {i[3]} {i[4]} {i[5]}"/>')
        for name, s in sites.get(body, []):
            out.append(f'{indent}  <site name="{name}" pos="{s[0]} {s[1]} {s[2]}"/>')
        for ch in children.get(body, []):
            out += write(ch, indent + "  ")
        out.append(f"{indent}</body>")
        return out

    site("driver_seat", "seat", origin_of("driver_seat", joints))
    world = [f'    <site name="{n}" pos="{s[0]} {s[1]} {s[2]}"/>' for n, s in sites.get("world", [])]
    for top in children.get("world", []):
        world += write(top, "    ")
    xml = "\n".join([
        '<mujoco model="truckride 6x4 tractor">',
        f'  <option gravity="0 0 0" timestep="{STEP_S}" integrator="Euler"/>',
        '  <worldbody>', *world, '  </worldbody>',
        '  <tendon>', *["    " + t for t in tendons], '  </tendon>',
        '  <actuator>', *["    " + a for a in actuators], '  </actuator>',
        '  <sensor><accelerometer name="seat" site="seat"/>'
        '<framequat name="cabin" objtype="body" objname="cabin"/></sensor>',
        '</mujoco>'])
    return xml, inputs


def truckride_modes():
    out = subprocess.run([exe, "modes", "--truck", str(TRUCK), "--model", "multibody",
                          "--no-preload-geometry", "--json"], check=True, capture_output=True, text=True)
    return [(m["name"], m["undamped_hz"], m["damping_ratio"]) for m in json.loads(out.stdout)["modes"]]


def truckride_run(model, repeats=0):
    """The scene through one of truckride's models (preloads' geometry off, as MuJoCo's
    springs): its series from the CSV, and with `repeats` the best wall time of runs that
    write no file."""
    text = SCENE.read_text().replace('truck = "../../models/tractor-6x4/truck.toml"', f'truck = "{TRUCK}"')
    scene = work / "class-c.toml"
    scene.write_text(text + "\n[multibody]\npreload_geometry = false\n")
    csv = work / f"{model}.csv"
    args = [exe, "run", str(scene), "--model", model, "--no-rrd", "--json"]
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        best = min(best or 1e9, time.perf_counter() - t0)
    subprocess.run(args + ["--csv", str(csv)], check=True, capture_output=True)
    return best, np.genfromtxt(csv, delimiter=",", names=True, deletechars="")


def mujoco_run(xml, inputs, plates, integrator, repeats=3):
    """The plates' motion (truckride's, sample by sample at the step) into MuJoCo."""
    model = mujoco.MjModel.from_xml_string(xml.replace('integrator="Euler"', f'integrator="{integrator}"'))
    data = mujoco.MjData(model)
    control = np.stack([k * plates[f"multibody.plate.{p}.displacement_m"] + c * plates[f"multibody.plate.{p}.velocity_m_s"]
                        for p, k, c in inputs], axis=1)
    state0 = np.zeros(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        _, sensors = mujoco.rollout.rollout(model, data, state0, control[None, :, :])
        best = min(best or 1e9, time.perf_counter() - t0)
    s = sensors[0]
    pitch = -2.0 * np.arctan2(s[:, 5], s[:, 3])  # truckride's sign: positive lifts the front
    return best, s[:, 2], pitch


def a_w(seat):
    path = work / "seat.csv"
    np.savetxt(path, seat, header="seat", comments="")
    out = subprocess.run([exe, "comfort", str(path), "--rate", str(1.0 / STEP_S), "--column", "seat",
                          "--weighting", "wk", "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["axes"]["seat"]["a_w_m_s2"]


xml, inputs = mjcf(TRUCK)
(work / "tractor.xml").write_text(xml)

mj = mujoco_modes(xml)
tr = truckride_modes()
# Each of truckride's modes paired with one of MuJoCo's, nearest pairs first (frequency
# ratio and damping ratio), no mode used twice.
pairs, used_t, used_m = {}, set(), set()
for cost, i, j in sorted((abs(np.log(m[0] / t[1])) + abs(m[1] - t[2]), i, j)
                         for i, t in enumerate(tr) for j, m in enumerate(mj)):
    if i not in used_t and j not in used_m:
        pairs[i] = j
        used_t.add(i)
        used_m.add(j)
rows = []
for i, (name, hz, zeta) in enumerate(tr):
    mhz, mzeta = mj[pairs[i]] if i in pairs else (float("nan"), float("nan"))
    rows.append({"mode": name, "truckride_hz": hz, "mujoco_hz": mhz, "truckride_damping_ratio": zeta,
                 "mujoco_damping_ratio": mzeta, "frequency_difference": mhz / hz - 1})
print(f"{'mode (truckride linearised, no preload geometry)':<48} {'truckride Hz':>12} {'MuJoCo Hz':>10} "
      f"{'difference':>11} {'zeta':>6} {'zeta MJ':>7}")
for r in rows:
    print(f"{r['mode']:<48} {r['truckride_hz']:12.4f} {r['mujoco_hz']:10.4f} {r['frequency_difference']:+11.2e} "
          f"{r['truckride_damping_ratio']:6.3f} {r['mujoco_damping_ratio']:7.3f}")
close = [r for r in rows if abs(r["frequency_difference"]) < 1e-5]
apart = [r for r in rows if abs(r["frequency_difference"]) >= 2e-3]
print(f"{len(rows)} modes of truckride's, {len(mj)} of MuJoCo's: {len(close)} within 1e-5, "
      f"{len(rows) - len(close) - len(apart)} within 2e-3, {len(apart)} further apart"
      + (f" ({', '.join(r['mode'] for r in apart)})" if apart else ""))

runs = {}
for model in ("linear", "linearised", "multibody"):
    wall, d = truckride_run(model, repeats=3)
    prefix = {"linear": "linear", "linearised": "linearised", "multibody": "multibody"}[model]
    runs[("truckride", model)] = (wall, d[f"{prefix}.seat.acceleration_m_s2"],
                                  d[f"{prefix}.cabin_pitch.angle_rad"])
_, plates = truckride_run("multibody")
reference = runs[("truckride", "linearised")]
for integrator in ("Euler", "implicitfast", "RK4"):
    runs[("MuJoCo", integrator)] = mujoco_run(xml, inputs, plates, integrator)

duration = float(plates["time_s"][-1])
print(f"class C at 60 km/h, {duration:g} s, step {STEP_S * 1e3:g} ms; seat and cab pitch r.m.s. against truckride's linearised run")
print(f"{'engine':<10} {'model':<13} {'seat a_w':>9} {'seat r.m.s.':>12} {'pitch r.m.s.':>13} {'x real time':>12}")
report = []
for (engine, model), (wall, seat, pitch) in runs.items():
    n = min(len(seat), len(reference[1]))
    ds = rms(seat[:n]) / rms(reference[1][:n]) - 1
    dp = rms(pitch[:n]) / rms(reference[2][:n]) - 1
    aw = a_w(seat)
    rtf = duration / wall
    print(f"{engine:<10} {model:<13} {aw:9.4f} {100 * ds:+11.3f}% {100 * dp:+12.3f}% {rtf:12.0f}")
    report.append({"engine": engine, "model": model, "seat_a_w_m_s2": aw, "seat_rms_difference": ds,
                   "cabin_pitch_rms_difference": dp, "real_time_factor": rtf})
print(json.dumps({"modes": rows, "runs": report}))
