"""The Python package against the CLI on the same input: JSON exactly, series within
1e-12; errors as exceptions of the right kind with the CLI's message; runs that release
the GIL."""

import csv
import json
import math
import os
import subprocess
import sys
import threading
import tomllib
from pathlib import Path

import numpy as np
import pytest

import truckride

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get(
    "TRUCKRIDE_BIN",
    str(Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "truckride"),
)


def cli(*args, cwd=ROOT):
    out = subprocess.run([BIN, *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def cli_json(*args):
    return json.loads(cli(*args))


@pytest.mark.parametrize(
    "truck, extra",
    [
        ("models/truck.toml", {}),
        ("models/truck.toml", {"scenario": 4, "set": ["seat.c=900"]}),
        ("models/full-truck/truck.toml", {}),
        ("models/tractor-6x4/truck.toml", {"set": ["suspension_drive_2.k=120000"]}),
    ],
)
def test_parameters_are_params_json(truck, extra):
    args = ["params", "--truck", truck, "--json"]
    if "scenario" in extra:
        args += ["--scenario", str(extra["scenario"])]
    for s in extra.get("set", []):
        args += ["--set", s]
    assert truckride.Truck(ROOT / truck, **extra).parameters() == cli_json(*args)


@pytest.mark.parametrize(
    "truck", ["models/truck.toml", "models/full-truck/truck.toml", "models/tractor-6x4/truck.toml"]
)
@pytest.mark.parametrize("model", ["linear", "multibody"])
def test_modes_are_modes_json(truck, model):
    expected = cli_json("modes", "--truck", truck, "--model", model, "--json")
    assert truckride.Truck(ROOT / truck).modes(model) == expected


def test_modes_without_the_preloads_geometry_are_modes_json():
    expected = cli_json("modes", "--model", "multibody", "--no-preload-geometry", "--json")
    assert truckride.Truck(ROOT / "models/truck.toml").modes("multibody", preload_geometry=False) == expected
    assert expected != cli_json("modes", "--model", "multibody", "--json")
    with pytest.raises(truckride.SceneError, match="preload_geometry"):
        truckride.Truck(ROOT / "models/truck.toml").modes("linear", preload_geometry=False)


@pytest.mark.parametrize(
    "args, kwargs",
    [
        ([], {}),
        (["--quantity", "acceleration", "--speed-kmh", "60", "--points", "50"],
         {"quantity": "acceleration", "speed_kmh": 60.0, "points": 50}),
        (["--model", "multibody", "--input", "front_left", "--output", "cabin_roll.angle_rad", "--points", "40"],
         {"model": "multibody", "input": "front_left", "output": "cabin_roll.angle_rad", "points": 40}),
    ],
)
def test_frf_is_frf_json(args, kwargs):
    expected = cli_json("frf", "--json", *args)
    got = truckride.Truck(ROOT / "models/truck.toml").frf(**kwargs)
    for k in ("frequency_hz", "magnitude", "phase_deg"):
        assert got[k].dtype == np.float64
        got[k] = got[k].tolist()
    assert got == expected


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--input", "drive_2", "--points", "40"], {"input": "drive_2", "points": 40}),
        (["--model", "multibody", "--input", "drive_1_left", "--points", "30"],
         {"model": "multibody", "input": "drive_1_left", "points": 30}),
    ],
)
def test_the_tractors_frf_per_axle_and_plate_is_frf_json(args, kwargs):
    truck = "models/tractor-6x4/truck.toml"
    expected = cli_json("frf", "--truck", truck, "--json", *args)
    got = truckride.Truck(ROOT / truck).frf(**kwargs)
    for k in ("frequency_hz", "magnitude", "phase_deg"):
        got[k] = got[k].tolist()
    assert got == expected


def test_rig_frf_is_frf_rig_json():
    args = ["--input", "front", "--fmax", "12", "--period-s", "1"]
    expected = cli_json("frf", "--rig", *args, "--json")
    got = truckride.Truck().frf(rig=True, input="front", fmax=12.0, period_s=1.0)
    assert got["frequency_hz"].dtype == np.float64
    got["frequency_hz"] = got["frequency_hz"].tolist()
    for plate in got["plates"]:
        for k in ("magnitude", "phase_deg", "analytic_magnitude", "analytic_phase_deg"):
            plate[k] = plate[k].tolist()
    assert got == expected
    assert [p["plate"] for p in got["plates"]] == ["front_left", "front_right"]
    # The servo rig follows its command at 1 Hz (gain within 5 %) and lags more at 12 Hz.
    gain = got["plates"][0]["magnitude"]
    assert abs(gain[0] - 1.0) < 0.05
    assert got["plates"][0]["phase_deg"][-1] < got["plates"][0]["phase_deg"][0]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = rows[0]
    columns = np.array(rows[1:], dtype=np.float64).T
    return dict(zip(names, columns))


@pytest.mark.parametrize(
    "scene, model",
    [
        ("scenes/bump-10kmh.toml", "both"),
        ("scenes/full-truck/bump-10kmh.toml", "multibody"),
        ("scenes/tractor-6x4/pothole-drive-2-left.toml", "both"),
    ],
)
def test_run_is_run_json_and_csv(tmp_path, scene, model):
    csv_path = tmp_path / "run.csv"
    expected = cli_json("run", scene, "--model", model, "--json", "--no-rrd", "--csv", str(csv_path))
    got = truckride.run(ROOT / scene, model=model)
    # The scene's path as given differs (relative there, absolute here).
    for s in (expected, got.summary):
        s.pop("scene")
    assert got.summary == expected
    columns = read_csv(csv_path)
    assert list(got.series) == list(columns)
    for name, values in columns.items():
        assert got.series[name].dtype == np.float64
        scale = max(1.0, float(np.max(np.abs(values))))
        assert np.max(np.abs(got.series[name] - values)) <= 1e-12 * scale, name


def test_run_explain_is_run_explain_json():
    expected = cli_json("run", "scenes/bump-10kmh.toml", "--json", "--no-rrd", "--explain")
    got = truckride.run(ROOT / "scenes/bump-10kmh.toml", explain=True)
    for s in (expected, got.summary):
        s.pop("scene")
    assert got.summary == expected
    e = got.summary["explain"]
    # The split adds up: the structure's share, each effect's and their interaction make
    # the total, which is the 3D seat r.m.s. against the half truck's.
    parts = e["structure_percent"] + sum(e["effects"].values()) + e["interaction_percent"]
    assert abs(parts - e["total_percent"]) < 1e-9 * max(1.0, abs(e["total_percent"]))
    rms = e["seat_rms_m_s2"]
    assert abs(100.0 * (rms["multibody"] / rms["linear"] - 1.0) - e["total_percent"]) < 1e-9
    assert "explain" not in truckride.run(ROOT / "scenes/bump-10kmh.toml").summary


def test_scenarios_are_scenarios_json():
    expected = cli_json("scenarios", "scenes/bump-10kmh.toml", "--only", "4,7", "--json")
    got = truckride.scenarios(ROOT / "scenes/bump-10kmh.toml", only=[4, 7])
    for s in (expected, got):
        s.pop("scene")
    assert got == expected
    assert [r["scenario"] for r in got["scenarios"]] == [1, 4, 7]


def test_compare_is_compare_json():
    expected = cli_json("compare", "--heights-m", "0.02,0.1", "--speeds-kmh", "10", "--json")
    got = truckride.compare(heights_m=[0.02, 0.1], speeds_kmh=[10])
    assert got == expected
    assert len(got["cells"]) == 2


@pytest.mark.parametrize(
    "args, kwargs",
    [
        ([], {}),
        (["--road", "iso8608", "--class", "D", "--speed-kmh", "40", "--mounts", "rear"],
         {"road": "iso8608", "road_class": "D", "speed_kmh": 40.0, "mounts": "rear"}),
    ],
)
def test_sweep_is_sweep_json(args, kwargs):
    grid = {"k": "20000:200000:3", "c": "1000:8000:3"}
    expected = cli_json("sweep", "--k", grid["k"], "--c", grid["c"], *args, "--json")
    got = truckride.sweep(grid["k"], grid["c"], **kwargs)
    assert got == expected
    assert len(got["k_values"]) == 3 and len(got["c_values"]) == 3


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--param", "seat.c=200:6000:3", "--param",
          "cabin_mount_front.k,cabin_mount_rear.k=20000:200000:2",
          "--constraint", "seat.max_travel_m<=0.05"],
         {"parameters": ["seat.c=200:6000:3", "cabin_mount_front.k,cabin_mount_rear.k=20000:200000:2"],
          "constraints": ["seat.max_travel_m<=0.05"]}),
        (["--truck", "models/full-truck/truck.toml", "--param", "seat.c=200:6000",
          "--design", "sobol", "--samples", "4", "--objective", "seat.vdv_m_s1_75"],
         {"truck": ROOT / "models/full-truck/truck.toml", "parameters": ["seat.c=200:6000"],
          "design": "sobol", "samples": 4, "objective": "seat.vdv_m_s1_75"}),
    ],
)
def test_a_study_over_parameters_is_sweep_param_json(args, kwargs):
    expected = cli_json("sweep", *args, "--json")
    got = truckride.sweep(**kwargs)
    assert got == expected
    assert got["designs_total"] == len(got["designs"]) == (6 if "design" not in kwargs else 4)


def test_a_sweep_is_either_the_grid_or_a_study():
    with pytest.raises(truckride.SceneError, match="give one of them"):
        truckride.sweep("1:2:2", "1:2:2", parameters=["seat.c=200:6000:2"])
    with pytest.raises(truckride.SceneError, match="needs samples"):
        truckride.sweep(parameters=["seat.c=200:6000"], design="lhs")


def test_optimise_is_optimise_json():
    expected = cli_json(
        "optimise", "--param", "seat.c=200:6000", "--param", "seat.k=5000:20000",
        "--constraint", "seat.max_travel_m<=0.05", "--max-evaluations", "30", "--json",
    )
    got = truckride.optimise(
        ["seat.c=200:6000", "seat.k=5000:20000"],
        constraints=["seat.max_travel_m<=0.05"],
        max_evaluations=30,
    )
    assert got == expected
    assert got["optimum"]["metrics"]["seat.a_w_m_s2"] < got["base"]["metrics"]["seat.a_w_m_s2"]


def test_a_scene_as_a_dict_is_the_scene_file():
    text = (ROOT / "scenes/bump-small-symmetric.toml").read_text()
    scene = tomllib.loads(text)
    scene.setdefault("truck", str(ROOT / "models/truck.toml"))
    from_dict = truckride.run(scene, model="linear")
    from_file = truckride.run(ROOT / "scenes/bump-small-symmetric.toml", model="linear")
    assert from_dict.series.keys() == from_file.series.keys()
    for k in from_file.series:
        assert np.array_equal(from_dict.series[k], from_file.series[k]), k


def test_comfort_on_numpy_is_comfort_json(tmp_path):
    t = np.arange(0, 20.0, 1 / 500.0)
    signal = 0.8 * np.sin(2 * np.pi * 4.0 * t) + 0.3 * np.sin(2 * np.pi * 11.0 * t)
    path = tmp_path / "a.csv"
    with open(path, "w") as f:
        f.write("t,az\n")
        for ti, v in zip(t, signal):
            f.write(f"{float(ti)!r},{float(v)!r}\n")
    expected = cli_json("comfort", str(path), "--column", "az", "--json")["axes"]["az"]
    assert truckride.comfort(signal, 500.0, "wk") == expected


def test_errors_are_exceptions_of_their_kind(tmp_path):
    bad = tmp_path / "truck.toml"
    bad.write_text((ROOT / "models/truck.toml").read_text().replace("gravity_m_s2 = 9.81", "gravity_m_s2 = [1"))
    with pytest.raises(truckride.DescriptionError) as e:
        truckride.Truck(bad).parameters()
    assert str(bad) in str(e.value)
    with pytest.raises(truckride.SceneError) as e:
        truckride.run({"duration_s": "long"}, model="linear")
    assert "duration_s" in str(e.value)
    with pytest.raises(truckride.SignalError) as e:
        truckride.comfort([0.0, float("nan"), 1.0], 500.0)
    assert "sample 1" in str(e.value)
    assert issubclass(truckride.SimulationError, truckride.Error)
    # A truck is read and checked when it is made, and its errors are truckride's.
    with pytest.raises(truckride.DescriptionError) as e:
        truckride.Truck(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value)
    assert type(e.value).__module__ == "truckride"
    assert type(e.value).__qualname__ == "DescriptionError"
    with pytest.raises(truckride.DescriptionError) as e:
        truckride.Truck(set=["seat.k=60000", "seat.k=62000"])
    assert "seat.k is given twice (60000 and 62000)" in str(e.value)
    # The interpreter carries on.
    assert truckride.comfort(np.zeros(1000), 500.0)["a_w_m_s2"] == 0.0


def test_a_run_releases_the_gil():
    # While a 3D run is in native code, another Python thread keeps running: with the
    # GIL held it could not take a single step until the run returned.
    done = threading.Event()
    steps = [0]

    def count():
        while not done.is_set():
            steps[0] += 1

    counter = threading.Thread(target=count)
    before = []

    def work():
        before.append(steps[0])
        truckride.run(ROOT / "scenes/full-truck/bump-10kmh.toml", model="multibody")
        before.append(steps[0])
        done.set()

    runner = threading.Thread(target=work)
    counter.start()
    runner.start()
    runner.join()
    counter.join()
    assert before[1] - before[0] > 1000, before


def test_ctrl_c_stops_a_long_run_at_once_and_writes_nothing(tmp_path):
    import signal
    import time
    import tomllib as toml

    scene = toml.loads((ROOT / "scenes/full-truck/iso8608-class-c-60kmh.toml").read_text())
    scene["truck"] = str(ROOT / "models/full-truck/truck.toml")
    scene["duration_s"] = 300.0
    rrd = tmp_path / "long.rrd"
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        truckride.run(scene, model="multibody", rrd=rrd)
    stopped = time.monotonic()
    timer.join()
    assert sent and stopped - sent[0] < 1.0, stopped - sent[0]
    # The computation itself stopped: in the next second this process uses little CPU
    # (the run left alone would use the whole second of a core for another 2 s).
    cpu = time.process_time()
    time.sleep(1.0)
    assert time.process_time() - cpu < 0.3
    assert not rrd.exists()
    assert list(tmp_path.iterdir()) == []
