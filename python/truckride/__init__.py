"""truckride from Python: the library itself (not the CLI), with the CLI's names.

    import truckride
    truck = truckride.Truck("models/truck.toml", scenario=4)
    truck.parameters()                      # what `truckride params --json` prints
    truck.modes("multibody")                # what `truckride modes --json` prints
    r = truckride.run("scenes/bump-10kmh.toml", model="multibody")
    r.summary                               # what `truckride run --json` prints
    r.series["multibody.seat.acceleration_m_s2"]   # a `run --csv` column, numpy
    truckride.comfort(signal, 500.0, "wk")  # ISO 2631-1 of one axis

Errors are `truckride.Error` and its kinds (`DescriptionError`, `SceneError`,
`ExcitationError`, `SimulationError`, `OutputError`, `SignalError`) with the CLI's
located message; warnings go through Python's `warnings` module.
"""

from __future__ import annotations

import json
import os
import warnings as _warnings
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _truckride
from ._truckride import (
    DescriptionError,
    Error,
    ExcitationError,
    OutputError,
    SceneError,
    SignalError,
    SimulationError,
)

__all__ = [
    "Truck",
    "RunResult",
    "run",
    "scenarios",
    "compare",
    "sweep",
    "optimise",
    "comfort",
    "Error",
    "DescriptionError",
    "SceneError",
    "ExcitationError",
    "SimulationError",
    "OutputError",
    "SignalError",
]

PathLike = Union[str, "os.PathLike[str]"]


def _scene_arguments(scene):
    """A scene file's path or a scene dict's JSON text."""
    if isinstance(scene, Mapping):
        return None, json.dumps(scene)
    if scene is not None:
        return os.fspath(scene), None
    return None, None


def _warn(messages: Sequence[str]) -> None:
    for m in messages:
        _warnings.warn(m, stacklevel=3)


class Truck:
    """A truck: its description file, a preset, a design scenario (Table 4.3) and
    overrides `NAME.FIELD=VALUE` (as `--set`)."""

    def __init__(
        self,
        path: Optional[PathLike] = None,
        preset: Optional[str] = None,
        scenario: Optional[int] = None,
        set: Optional[Sequence[str]] = None,
    ) -> None:
        self.path = None if path is None else os.fspath(path)
        self.preset = preset
        self.scenario = scenario
        self.set = list(set or [])
        # Read and checked now, as the CLI reads it: a missing file or a bad value is an
        # error here, not at the first use.
        _warn(_truckride.check_truck(self.path, self.preset, self.scenario, self.set))

    def parameters(self) -> Dict[str, Any]:
        """The 7-DOF parameters derived from the truck: `truckride params --json`."""
        text, warnings = _truckride.parameters(self.path, self.preset, self.scenario, self.set)
        _warn(warnings)
        return json.loads(text)


    def modes(self, model: str = "linear", preload_geometry: bool = True) -> Dict[str, Any]:
        """The modes of the half truck (`linear`) or of the 3D truck linearised about its
        static equilibrium (`multibody`): `truckride modes --json`; `preload_geometry=False`
        is `--no-preload-geometry` (the 3D truck only)."""
        text, warnings = _truckride.modes(
            model, self.path, self.preset, self.scenario, self.set, preload_geometry
        )
        _warn(warnings)
        return json.loads(text)


    def frf(
        self,
        model: str = "linear",
        input: str = "both",
        output: str = "seat",
        quantity: str = "displacement",
        fmin: Optional[float] = None,
        fmax: Optional[float] = None,
        points: int = 500,
        spacing: str = "log",
        speed_kmh: Optional[float] = None,
        rig: bool = False,
        scene: Union[PathLike, Mapping[str, Any], None] = None,
        amplitude_m: float = 0.001,
        period_s: float = 2.0,
    ) -> Dict[str, Any]:
        """The frequency response per unit road displacement (`truckride frf --json`),
        `frequency_hz`, `magnitude` and `phase_deg` as numpy arrays.

        With `rig=True`, the servo rig's own response from command to plate displacement
        with this truck on it (`truckride frf --rig --json`): a periodic multisine of
        `amplitude_m` r.m.s. and period `period_s` on the plates of `input`, simulated on
        the `scene`'s rig (default: the class C servo scene) in servo mode; per plate the
        measured and the analytic gain and phase (numpy arrays), the -3 dB bandwidth and
        the lag at 10 Hz. The GIL is released while it runs."""
        if rig:
            path, scene_json = _scene_arguments(scene)
            text = _truckride.rig_frf(
                path, scene_json, self.path, self.preset, self.scenario, self.set, input,
                fmin, fmax, float(amplitude_m), float(period_s),
            )
            d = json.loads(text)
            _warn(d["warnings"])
            d["frequency_hz"] = np.asarray(d["frequency_hz"], dtype=np.float64)
            for plate in d["plates"]:
                for k in ("magnitude", "phase_deg", "analytic_magnitude", "analytic_phase_deg"):
                    plate[k] = np.asarray(plate[k], dtype=np.float64)
            return d
        if scene is not None:
            raise SceneError("frf: scene is for rig=True (the rig's own response)")
        text = _truckride.frf(
            self.path, self.preset, self.scenario, self.set, model, input, output,
            quantity, speed_kmh, fmin, fmax, int(points), spacing,
        )
        d = json.loads(text)
        _warn(d["warnings"])
        for k in ("frequency_hz", "magnitude", "phase_deg"):
            d[k] = np.asarray(d[k], dtype=np.float64)
        return d


class RunResult:
    """A run: `summary` is the dict `truckride run --json` prints, `series` maps every
    `run --csv` column name (`time_s`, `multibody.seat.acceleration_m_s2`, ...) to a
    float64 numpy array."""

    def __init__(self, summary: Dict[str, Any], series: Dict[str, np.ndarray]) -> None:
        self.summary = summary
        self.series = series

    def to_pandas(self):
        """The series as a pandas DataFrame indexed by time (needs pandas)."""
        import pandas as pd

        frame = pd.DataFrame({k: v for k, v in self.series.items() if k != "time_s"})
        frame.index = pd.Index(self.series["time_s"], name="time_s")
        return frame


def run(
    scene: Union[PathLike, Mapping[str, Any], None] = None,
    model: Optional[str] = None,
    truck: Optional[PathLike] = None,
    preset: Optional[str] = None,
    scenario: Optional[int] = None,
    set: Optional[Sequence[str]] = None,
    rrd: Optional[PathLike] = None,
    explain: bool = False,
) -> RunResult:
    """Runs a scene (a file, or a dict with the TOML's structure; default the thesis
    bump) through `model` (linear, linearised, multibody, both, all; default the
    scene's), as `truckride run` does; writes a rerun recording to `rrd` if given. With
    `explain`, the summary's `explain` splits the 3D and the 7-DOF seat r.m.s.'s
    difference into the 3D structure and each nonlinear effect (`run --explain`). The
    GIL is released while it runs."""
    path, scene_json = _scene_arguments(scene)
    text, names, columns, warnings = _truckride.run(
        path,
        scene_json,
        model,
        None if truck is None else os.fspath(truck),
        preset,
        scenario,
        list(set or []),
        None if rrd is None else os.fspath(rrd),
        bool(explain),
    )
    _warn(warnings)
    series = {n: np.asarray(c, dtype=np.float64) for n, c in zip(names, columns)}
    return RunResult(json.loads(text), series)


def scenarios(
    scene: Union[PathLike, Mapping[str, Any], None] = None,
    models: Sequence[str] = ("linear", "multibody"),
    only: Sequence[int] = (),
    truck: Optional[PathLike] = None,
    preset: Optional[str] = None,
    set: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The twelve cabin-suspension design scenarios of Table 4.3 (or `only` some; the
    reference, scenario 1, always runs) through `models`: `truckride scenarios --json`.
    The GIL is released while they run."""
    path, scene_json = _scene_arguments(scene)
    text = _truckride.scenarios(
        path,
        scene_json,
        list(models),
        list(only),
        None if truck is None else os.fspath(truck),
        preset,
        list(set or []),
    )
    return json.loads(text)


def compare(
    scene: Union[PathLike, Mapping[str, Any], None] = None,
    heights_m: Sequence[float] = (),
    speeds_kmh: Sequence[float] = (),
    length_m: float = 0.5,
    attribution: bool = True,
    tyre_envelope: str = "point",
    truck: Optional[PathLike] = None,
    preset: Optional[str] = None,
    scenario: Optional[int] = None,
    set: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The half truck against the 3D truck over cosine bumps of `heights_m` at
    `speeds_kmh` (the CLI's defaults when empty), with which nonlinear effect makes them
    differ: `truckride compare --json`. The GIL is released while they run."""
    path, scene_json = _scene_arguments(scene)
    text = _truckride.compare(
        path,
        scene_json,
        [float(h) for h in heights_m],
        [float(v) for v in speeds_kmh],
        float(length_m),
        bool(attribution),
        tyre_envelope,
        None if truck is None else os.fspath(truck),
        preset,
        scenario,
        list(set or []),
    )
    return json.loads(text)


def sweep(
    k: Optional[str] = None,
    c: Optional[str] = None,
    scene: Union[PathLike, Mapping[str, Any], None] = None,
    mounts: str = "both",
    model: str = "linear",
    road: str = "scene",
    road_class: str = "C",
    speed_kmh: float = 60.0,
    tracks: str = "independent",
    seed: int = 1,
    duration_s: Optional[float] = None,
    max_travel_m: Optional[float] = None,
    min_seat_hz: float = 1.0,
    cross_check: bool = True,
    truck: Optional[PathLike] = None,
    preset: Optional[str] = None,
    scenario: Optional[int] = None,
    set: Optional[Sequence[str]] = None,
    parameters: Optional[Sequence[str]] = None,
    design: str = "grid",
    samples: Optional[int] = None,
    objective: Optional[str] = None,
    constraints: Sequence[str] = (),
) -> Dict[str, Any]:
    """A sweep, as `truckride sweep --json` gives it (`road_class` is the CLI's `--class`).

    With `k` and `c` (`FROM:TO:N`, N/m and N s/m): the cab-mount grid on the `mounts`,
    each design's seat a_w, travel and constraints, and the optimum (`--k K --c C`).

    With `parameters` (`NAME.FIELD=FROM:TO[:N]`, fields set alike joined by commas): a
    study over any parameters (`--param`), its designs a grid, a Latin hypercube
    (`design="lhs"`) or a Sobol sample (`design="sobol"`) of `samples` designs, judged by
    `objective` under `constraints` (`METRIC<=LIMIT` or `>=`). The GIL is released while
    it runs."""
    path, scene_json = _scene_arguments(scene)
    truck_path = None if truck is None else os.fspath(truck)
    if parameters is not None:
        if k is not None or c is not None:
            raise SceneError(
                "sweep: k and c are the cab-mount grid, parameters a study over any "
                "parameters; give one of them"
            )
        text, warnings = _truckride.study(
            list(parameters), path, scene_json, design, samples, objective, list(constraints),
            model, road, road_class, float(speed_kmh), tracks, int(seed), duration_s,
            truck_path, preset, scenario, list(set or []),
        )
        _warn(warnings)
        return json.loads(text)
    if k is None or c is None:
        raise SceneError("sweep: give k and c (the cab-mount grid) or parameters")
    if samples is not None or objective is not None or constraints or design != "grid":
        raise SceneError(
            "sweep: design, samples, objective and constraints are for a study over "
            "parameters; the cab-mount grid takes k, c, max_travel_m and min_seat_hz"
        )
    text = _truckride.sweep(
        k, c, path, scene_json, mounts, model, road, road_class, float(speed_kmh), tracks,
        int(seed), duration_s, max_travel_m, float(min_seat_hz), bool(cross_check),
        truck_path, preset, scenario, list(set or []),
    )
    return json.loads(text)


def optimise(
    parameters: Sequence[str],
    scene: Union[PathLike, Mapping[str, Any], None] = None,
    objective: Optional[str] = None,
    constraints: Sequence[str] = (),
    initial_samples: int = 16,
    max_evaluations: int = 300,
    model: str = "linear",
    road: str = "scene",
    road_class: str = "C",
    speed_kmh: float = 60.0,
    tracks: str = "independent",
    seed: int = 1,
    duration_s: Optional[float] = None,
    truck: Optional[PathLike] = None,
    preset: Optional[str] = None,
    scenario: Optional[int] = None,
    set: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """Constrained minimisation over `parameters` (`NAME.FIELD=FROM:TO`, fields set alike
    joined by commas), a Sobol start then Nelder-Mead, the optimum confirmed by a full
    run: `truckride optimise --json`. `constraints` are `METRIC<=LIMIT` or `>=`. The GIL
    is released while it runs."""
    path, scene_json = _scene_arguments(scene)
    text, warnings = _truckride.optimise(
        list(parameters), path, scene_json, objective, list(constraints), int(initial_samples),
        int(max_evaluations), model, road, road_class, float(speed_kmh), tracks, int(seed),
        duration_s, None if truck is None else os.fspath(truck), preset, scenario,
        list(set or []),
    )
    _warn(warnings)
    return json.loads(text)


def comfort(signal: Sequence[float], rate_hz: float, weighting: str = "wk") -> Dict[str, Any]:
    """ISO 2631-1 of one acceleration signal (m/s^2 sampled at `rate_hz`): a_w, VDV,
    MTVV, crest factor, the comfort band, as `truckride comfort --json` gives per axis."""
    values = np.asarray(signal, dtype=np.float64).ravel().tolist()
    return json.loads(_truckride.comfort(values, float(rate_hz), weighting))
