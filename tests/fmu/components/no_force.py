"""An FMU without `force_n` (its output is `f`), for tests/semi_active_fmu.rs: refused."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class NoForce(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.f = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("f", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.f = -1000.0 * self.rate_m_s
        return True
