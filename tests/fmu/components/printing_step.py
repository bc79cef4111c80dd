"""A damper FMU that prints in its step (as a controller left with a debugging print
does), for tests/semi_active_fmu.rs: its lines go to standard error with its name, and
`run --json` stays one JSON document."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class PrintingStep(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        if current_time < 0.01:
            print(f"printing_step: t = {current_time:.3f} s, rate = {self.rate_m_s:.6f} m/s")
        self.force_n = -1000.0 * self.rate_m_s
        return True
