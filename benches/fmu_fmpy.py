"""Benchmark (not a test): truckride's FMU through FMPy against `truckride run` on the
thesis bump, 20 s at a 2 ms communication step (the physics step). Reports the FMU's
real-time factor and the interface's overhead per communication step.

    cargo build --release && python3 benches/fmu_fmpy.py [--fmi 2|3]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from fmpy import read_model_description, simulate_fmu

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
target = os.environ.get("CARGO_TARGET_DIR", os.path.join(root, "target"))
exe = os.path.join(target, "release", "truckride")
fmi = sys.argv[sys.argv.index("--fmi") + 1] if "--fmi" in sys.argv else "2"
work = tempfile.mkdtemp(prefix="truckride-fmu-bench-")

# The scene: the thesis bump, run for 20 s.
scene_text = open(os.path.join(root, "scenes", "bump-10kmh.toml")).read()
scene_text = scene_text.replace('truck = "../models/truck.toml"', f'truck = "{root}/models/truck.toml"')
lines = [l if not l.startswith("duration_s") else "duration_s = 20.0" for l in scene_text.splitlines()]
scene = os.path.join(work, "bump-20s.toml")
open(scene, "w").write("\n".join(lines) + "\n")

run_csv = os.path.join(work, "run.csv")
t0 = time.perf_counter()
subprocess.run([exe, "run", scene, "--model", "multibody", "--csv", run_csv], check=True, stdout=subprocess.DEVNULL)
run_s = time.perf_counter() - t0

fmu = os.path.join(work, "truck.fmu")
subprocess.run([exe, "fmu", "--out", fmu, "--fmi", fmi], check=True, stdout=subprocess.DEVNULL)
data = np.genfromtxt(run_csv, delimiter=",", names=True, deletechars="")
plates = ["front_left", "front_right", "rear_left", "rear_right"]
names = [f"plate.{p}.{q}" for p in plates for q in ("displacement_m", "velocity_m_s")]
inputs = np.zeros(len(data), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
inputs["time"] = data["time_s"]
for n in names:
    inputs[n] = data["multibody." + n]
dt = 0.002
steps = int(round(data["time_s"][-1] / dt))


def timed(outputs):
    t0 = time.perf_counter()
    simulate_fmu(fmu, stop_time=float(data["time_s"][-1]), step_size=dt, output_interval=dt, input=inputs, output=outputs)
    return time.perf_counter() - t0


md = read_model_description(fmu)
all_outputs = [v.name for v in md.modelVariables if v.causality == "output"]
seat_only = timed(["seat.acceleration_m_s2"])
everything = timed(all_outputs)
simulated_s = steps * dt
print(json.dumps({
    "fmi_version": fmi,
    "steps": steps,
    "simulated_s": simulated_s,
    "truckride_run_wall_s": run_s,
    "fmu_one_output_wall_s": seat_only,
    "fmu_all_outputs_wall_s": everything,
    "outputs": len(all_outputs),
    "fmu_real_time_factor_one_output": simulated_s / seat_only,
    "fmu_real_time_factor_all_outputs": simulated_s / everything,
    "overhead_per_step_us_one_output": (seat_only - run_s) / steps * 1e6,
    "overhead_per_step_us_all_outputs": (everything - run_s) / steps * 1e6,
}, indent=2))
