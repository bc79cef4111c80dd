"""Karnopp's skyhook as a semi-active damper's force, as an FMI 3.0 co-simulation FMU
(pythonfmu3): `skyhook_damper.py`'s controller with FMI 3's variables (see there for the
inputs, the output and the law). Built by `python3 models/fmu/build.py`.
"""

from pythonfmu3 import Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64

import skyhook_law


class SkyhookDamper3(Fmi3Slave):
    author = "truckride"
    description = "Karnopp's skyhook: a semi-active damper's force from the sprung side's velocity"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        skyhook_law.start(self)
        self.register_variable(
            Float64("time", causality=Fmi3Causality.independent, variability=Fmi3Variability.continuous)
        )
        for name in skyhook_law.INPUTS:
            self.register_variable(Float64(name, causality=Fmi3Causality.input))
        for name in skyhook_law.PARAMETERS:
            self.register_variable(
                Float64(name, causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable)
            )
        self.register_variable(Float64(skyhook_law.OUTPUT, causality=Fmi3Causality.output))

    def do_step(self, current_time, step_size):
        skyhook_law.step(self)
        return True
