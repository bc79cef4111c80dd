"""Karnopp's skyhook as a semi-active damper's force, as an FMI 2.0 co-simulation FMU
(pythonfmu): the controller of truckride's built-in `skyhook` law, outside truckride.

Inputs (truckride's force-element contract): `rate_m_s` (the element's extension rate)
and `child_velocity_m_s` (the sprung side's absolute velocity along the element).
Output `force_n`: the damper's force on the child along the extension (positive pushes
the attachment points apart). Parameters: `c_sky`, `c_min`, `c_max` (N s/m), `on_off`
(1: on-off, 0: continuous), `force_max_n` (N).

The law is `skyhook_law.py` (bundled into the FMU). Built by `python3 models/fmu/build.py`.
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from skyhook_law import skyhook_force


class SkyhookDamper(Fmi2Slave):
    author = "truckride"
    description = "Karnopp's skyhook: a semi-active damper's force from the sprung side's velocity"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.child_velocity_m_s = 0.0
        self.c_sky = 4000.0
        self.c_min = 300.0
        self.c_max = 6000.0
        self.on_off = 0.0
        self.force_max_n = 1.0e12
        self.force_n = 0.0
        for name in ("rate_m_s", "child_velocity_m_s"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name in ("c_sky", "c_min", "c_max", "on_off", "force_max_n"):
            self.register_variable(
                Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
            )
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.force_n = skyhook_force(
            self.c_sky, self.c_min, self.c_max, self.on_off, self.force_max_n,
            self.rate_m_s, self.child_velocity_m_s,
        )
        return True
