"""Benchmark (not a test): what one 3D step costs, start-up excluded (issue 38's measure).

For the thesis truck on the thesis bump and the full truck on class C at 60 km/h, both at
their 2 ms step and without a recording (`truckride run --model multibody --no-rrd`):

- CPU time per step: the CPU time (user + system) of a 60-s run less that of a 1-s run,
  over the 29 500 steps between them, so that start-up and model building drop out; best
  of five each; and the real-time factor it gives;
- instructions per step (with valgrind installed): callgrind's count of a 10-s run less a
  1-s run, over 4 500 steps. Unlike the time, it does not move with the machine's load, so
  it is the measure of a change's before and after.

    cargo build --release && python3 benches/step_cost.py
"""
import os
import pathlib
import re
import resource
import shutil
import subprocess
import tempfile

root = pathlib.Path(__file__).resolve().parents[1]
target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
exe = str(target / "release" / "truckride")
work = pathlib.Path(tempfile.mkdtemp(prefix="truckride-step-cost-"))
STEP_S = 0.002
TRUCKS = [
    ("thesis truck, thesis bump", "scenes/bump-10kmh.toml", "models/truck.toml"),
    ("full truck, class C 60 km/h", "scenes/full-truck/iso8608-class-c-60kmh.toml",
     "models/full-truck/truck.toml"),
]


def scene(source, truck, duration_s):
    lines = [line for line in (root / source).read_text().splitlines() if not line.startswith("truck =")]
    lines = [f"duration_s = {duration_s}" if line.startswith("duration_s") else line for line in lines]
    path = work / f"{pathlib.Path(source).stem}-{pathlib.Path(truck).parent.name}-{duration_s}.toml"
    path.write_text(f'truck = "{root / truck}"\n' + "\n".join(lines) + "\n")
    return path


def args(path):
    return [exe, "run", str(path), "--model", "multibody", "--no-rrd", "--json"]


def cpu_s(path, repeats=5):
    best = None
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(args(path), check=True, capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        spent = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        best = spent if best is None else min(best, spent)
    return best


def instructions(path):
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *args(path)],
                         check=True, capture_output=True, text=True)
    return int(re.search(r"Collected : (\d+)", out.stderr).group(1))


for name, source, truck in TRUCKS:
    long, short = cpu_s(scene(source, truck, 60.0)), cpu_s(scene(source, truck, 1.0))
    per_step = (long - short) / (59.0 / STEP_S)
    line = f"{name}: {per_step * 1e6:.2f} us per step, {STEP_S / per_step:.0f}x real time"
    if shutil.which("valgrind"):
        count = (instructions(scene(source, truck, 10.0)) - instructions(scene(source, truck, 1.0))) / (9.0 / STEP_S)
        line += f", {count:,.0f} instructions per step"
    print(line)
