"""A damper FMU whose force turns NaN at t >= 0.5 s, for tests/semi_active_fmu.rs."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class NanForce(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time_s = 0.0
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("time_s", causality=Fmi2Causality.input))
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.force_n = float("nan") if self.time_s >= 0.5 else -1000.0 * self.rate_m_s
        return True
