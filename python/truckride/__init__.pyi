import os
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

PathLike = Union[str, os.PathLike[str]]

class Error(Exception): ...
class DescriptionError(Error): ...
class SceneError(Error): ...
class ExcitationError(Error): ...
class SimulationError(Error): ...
class OutputError(Error): ...
class SignalError(Error): ...

class Truck:
    path: Optional[str]
    preset: Optional[str]
    scenario: Optional[int]
    set: list[str]
    def __init__(
        self,
        path: Optional[PathLike] = ...,
        preset: Optional[str] = ...,
        scenario: Optional[int] = ...,
        set: Optional[Sequence[str]] = ...,
    ) -> None: ...
    def parameters(self) -> Dict[str, Any]: ...
    def modes(self, model: str = ..., preload_geometry: bool = ...) -> Dict[str, Any]: ...
    def frf(
        self,
        model: str = ...,
        input: str = ...,
        output: str = ...,
        quantity: str = ...,
        fmin: Optional[float] = ...,
        fmax: Optional[float] = ...,
        points: int = ...,
        spacing: str = ...,
        speed_kmh: Optional[float] = ...,
        rig: bool = ...,
        scene: Union[PathLike, Mapping[str, Any], None] = ...,
        amplitude_m: float = ...,
        period_s: float = ...,
) -> Dict[str, Any]: ...

class RunResult:
    summary: Dict[str, Any]
    series: Dict[str, np.ndarray]
    def to_pandas(self) -> Any: ...

def run(
    scene: Union[PathLike, Mapping[str, Any], None] = ...,
    model: Optional[str] = ...,
    truck: Optional[PathLike] = ...,
    preset: Optional[str] = ...,
    scenario: Optional[int] = ...,
    set: Optional[Sequence[str]] = ...,
    rrd: Optional[PathLike] = ...,
    explain: bool = ...,
) -> RunResult: ...
def scenarios(
    scene: Union[PathLike, Mapping[str, Any], None] = ...,
    models: Sequence[str] = ...,
    only: Sequence[int] = ...,
    truck: Optional[PathLike] = ...,
    preset: Optional[str] = ...,
    set: Optional[Sequence[str]] = ...,
) -> Dict[str, Any]: ...
def compare(
    scene: Union[PathLike, Mapping[str, Any], None] = ...,
    heights_m: Sequence[float] = ...,
    speeds_kmh: Sequence[float] = ...,
    length_m: float = ...,
    attribution: bool = ...,
    tyre_envelope: str = ...,
    truck: Optional[PathLike] = ...,
    preset: Optional[str] = ...,
    scenario: Optional[int] = ...,
    set: Optional[Sequence[str]] = ...,
) -> Dict[str, Any]: ...
def sweep(
    k: Optional[str] = ...,
    c: Optional[str] = ...,
    scene: Union[PathLike, Mapping[str, Any], None] = ...,
    mounts: str = ...,
    model: str = ...,
    road: str = ...,
    road_class: str = ...,
    speed_kmh: float = ...,
    tracks: str = ...,
    seed: int = ...,
    duration_s: Optional[float] = ...,
    max_travel_m: Optional[float] = ...,
    min_seat_hz: float = ...,
    cross_check: bool = ...,
    truck: Optional[PathLike] = ...,
    preset: Optional[str] = ...,
    scenario: Optional[int] = ...,
    set: Optional[Sequence[str]] = ...,
    parameters: Optional[Sequence[str]] = ...,
    design: str = ...,
    samples: Optional[int] = ...,
    objective: Optional[str] = ...,
    constraints: Sequence[str] = ...,
) -> Dict[str, Any]: ...
def optimise(
    parameters: Sequence[str],
    scene: Union[PathLike, Mapping[str, Any], None] = ...,
    objective: Optional[str] = ...,
    constraints: Sequence[str] = ...,
    initial_samples: int = ...,
    max_evaluations: int = ...,
    model: str = ...,
    road: str = ...,
    road_class: str = ...,
    speed_kmh: float = ...,
    tracks: str = ...,
    seed: int = ...,
    duration_s: Optional[float] = ...,
    truck: Optional[PathLike] = ...,
    preset: Optional[str] = ...,
    scenario: Optional[int] = ...,
    set: Optional[Sequence[str]] = ...,
) -> Dict[str, Any]: ...
def comfort(signal: Sequence[float], rate_hz: float, weighting: str = ...) -> Dict[str, Any]: ...
