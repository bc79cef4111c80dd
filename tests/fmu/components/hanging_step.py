"""A damper FMU whose step never returns from t >= 0.2 s (a controller caught in a loop,
holding Python's lock), for tests/semi_active_fmu.rs: the run is stopped after the
element's fmu_timeout_s, naming it."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class HangingStep(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        while current_time >= 0.2:
            pass
        self.force_n = -1000.0 * self.rate_m_s
        return True
