"""Benchmark (not a test): what the 3D step costs and how far it is from converged, side by
side in one run (issue 25's measures). For the thesis truck on the 20-s thesis bump and the
full truck on class C at 60 km/h: the real-time factor of `truckride run --model
multibody --no-rrd` at the scene's step (best of three, process start included), and each
seat and cab channel's r.m.s. against a converged run at 0.125 ms (relative difference of
the r.m.s., and of the series; on the symmetric thesis bump the lateral and roll channels
are the asymmetry, read by their values); then the roll and lateral responses on the symmetric
thesis bump of both trucks (cab roll r.m.s., rad; seat lateral r.m.s., m/s^2). Then the
other two speeds of issue 25: what a recording adds to the run it records (the default
models on the 20-s thesis bump, `--rrd` against `--no-rrd`, best of five each, the file
written and synced) and the 100 x 100 linear cab-mount sweep on the thesis bump (best of
three, two threads).

    cargo build --release && python3 benches/step_accuracy.py
"""
import json
import os
import pathlib
import subprocess
import tempfile
import time

import numpy as np

root = pathlib.Path(__file__).resolve().parents[1]
target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
exe = str(target / "release" / "truckride")
work = pathlib.Path(tempfile.mkdtemp(prefix="truckride-step-bench-"))

CHANNELS = [
    "seat.acceleration_m_s2",
    "driver_seat.acceleration_x_m_s2",
    "driver_seat.acceleration_y_m_s2",
    "driver_seat.acceleration_z_m_s2",
    "cabin.acceleration_m_s2",
    "cabin_pitch.angle_rad",
    "cabin_roll.angle_rad",
]


def scene(name, source, truck, duration_s, step_s):
    text = (root / source).read_text().splitlines()
    out = []
    for line in text:
        if line.startswith("truck ="):
            continue
        if line.startswith("duration_s"):
            line = f"duration_s = {duration_s}"
        if line.startswith("time_step_s"):
            line = f"time_step_s = {step_s}"
        out.append(line)
    path = work / f"{name}-{step_s}.toml"
    path.write_text(f'truck = "{root / truck}"\n' + "\n".join(out) + "\n")
    return path


def run(path, csv=None):
    args = [exe, "run", str(path), "--model", "multibody", "--no-rrd", "--json"]
    if csv:
        args += ["--csv", str(csv)]
    t0 = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True)
    return time.perf_counter() - t0, json.loads(out.stdout)


def series(csv):
    data = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    return {n[len("multibody."):]: data[n] for n in data.dtype.names if n.startswith("multibody.")}


cases = [
    ("thesis truck, thesis bump 20 s", "scenes/bump-10kmh.toml", "models/truck.toml", 20.0),
    ("full truck, class C 60 km/h 20 s", "scenes/full-truck/iso8608-class-c-60kmh.toml", "models/full-truck/truck.toml", 20.0),
]
report = {}
for label, source, truck, duration in cases:
    default = 0.002
    fast = scene("case", source, truck, duration, default)
    best = min(run(fast)[0] for _ in range(3))
    run(fast, work / "default.csv")
    run(scene("case", source, truck, duration, 0.000125), work / "converged.csv")
    a, b = series(work / "default.csv"), series(work / "converged.csv")
    # The converged run's samples at the default run's times (both at the output rate).
    errors = {}
    for c in CHANNELS:
        if c not in a or c not in b:
            continue
        x, y = a[c], b[c][: len(a[c])]
        rms_x, rms_y = np.sqrt(np.mean(x * x)), np.sqrt(np.mean(y * y))
        errors[c] = {
            "rms": float(rms_x),
            "converged_rms": float(rms_y),
            "rms_difference_percent": 100.0 * (rms_x / rms_y - 1.0) if rms_y > 0 else None,
            "series_difference_percent": 100.0 * np.sqrt(np.mean((x - y) ** 2)) / rms_y if rms_y > 0 else None,
        }
    report[label] = {"real_time_factor": duration / best, "run_s": best, "channels": errors}

symmetric = {}
for label, truck in [("thesis truck", "models/truck.toml"), ("full truck", "models/full-truck/truck.toml")]:
    _, d = run(scene("sym", "scenes/bump-10kmh.toml", truck, 10.0, 0.002))
    m = d["models"]["multibody"]
    symmetric[label] = {
        "cab_roll_rms_rad": m["cabin"]["roll_rms_rad"],
        "seat_lateral_a_w_m_s2": m["seat"]["axes"]["y"]["a_w_m_s2"],
    }

def best_of(n, args):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return min(times)


bump20 = scene("rec", "scenes/bump-10kmh.toml", "models/truck.toml", 20.0, 0.002)
bare = best_of(5, [exe, "run", str(bump20), "--no-rrd", "--json"])
recorded = best_of(5, [exe, "run", str(bump20), "--rrd", str(work / "bump20.rrd"), "--json"])
rrd_mib = (work / "bump20.rrd").stat().st_size / 2**20
sweep_s = best_of(3, [exe, "sweep", "--k", "20000:200000:100", "--c", "500:10000:100",
                      "--no-cross-check", "--json"])
speeds = {"run_without_recording_s": bare, "run_with_recording_s": recorded,
          "recording_share_percent": 100.0 * (recorded / bare - 1.0), "rrd_mib": rrd_mib,
          "linear_sweep_100x100_s": sweep_s}

for label, r in report.items():
    print(f"{label}: {r['real_time_factor']:.0f}x real time ({r['run_s']:.3f} s)")
    for c, e in r["channels"].items():
        rd, sd = e["rms_difference_percent"], e["series_difference_percent"]
        print(f"  {c:<36} {e['rms']:.4e} against {e['converged_rms']:.4e}: r.m.s. {rd:+9.3f} %, series {sd:9.3f} %")
print("symmetric thesis bump at 2 ms:")
for label, s in symmetric.items():
    print(f"  {label:<14} cab roll r.m.s. {s['cab_roll_rms_rad']:.3e} rad, seat lateral a_w {s['seat_lateral_a_w_m_s2']:.3e} m/s^2")
print(f"recording: run {bare:.3f} s without, {recorded:.3f} s with ({rrd_mib:.2f} MiB): "
      f"+{speeds['recording_share_percent']:.1f} % of the run")
print(f"linear sweep 100 x 100 on the thesis bump: {sweep_s:.3f} s")
print(json.dumps({"runs": report, "symmetric": symmetric, "speeds": speeds}))
