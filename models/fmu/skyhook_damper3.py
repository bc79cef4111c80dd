"""Karnopp's skyhook as a semi-active damper's force, as an FMI 3.0 co-simulation FMU
(pythonfmu3): `skyhook_damper.py`'s controller with FMI 3's variables (see there for the
inputs, the output and the law). Built by `python3 models/fmu/build.py`.
"""

from pythonfmu3 import Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64

from skyhook_law import skyhook_force


class SkyhookDamper3(Fmi3Slave):
    author = "truckride"
    description = "Karnopp's skyhook: a semi-active damper's force from the sprung side's velocity"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.rate_m_s = 0.0
        self.child_velocity_m_s = 0.0
        self.c_sky = 4000.0
        self.c_min = 300.0
        self.c_max = 6000.0
        self.on_off = 0.0
        self.force_max_n = 1.0e12
        self.force_n = 0.0
        self.register_variable(
            Float64("time", causality=Fmi3Causality.independent, variability=Fmi3Variability.continuous)
        )
        for name in ("rate_m_s", "child_velocity_m_s"):
            self.register_variable(Float64(name, causality=Fmi3Causality.input))
        for name in ("c_sky", "c_min", "c_max", "on_off", "force_max_n"):
            self.register_variable(
                Float64(name, causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable)
            )
        self.register_variable(Float64("force_n", causality=Fmi3Causality.output))

    def do_step(self, current_time, step_size):
        self.force_n = skyhook_force(
            self.c_sky, self.c_min, self.c_max, self.on_off, self.force_max_n,
            self.rate_m_s, self.child_velocity_m_s,
        )
        return True
