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

import skyhook_law


class SkyhookDamper(Fmi2Slave):
    author = "truckride"
    description = "Karnopp's skyhook: a semi-active damper's force from the sprung side's velocity"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        skyhook_law.start(self)
        for name in skyhook_law.INPUTS:
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name in skyhook_law.PARAMETERS:
            self.register_variable(
                Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
            )
        self.register_variable(Real(skyhook_law.OUTPUT, causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        skyhook_law.step(self)
        return True
