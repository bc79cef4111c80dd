"""A damper FMU that pushes with 1e9 N from t >= 0.3 s (a controller whose gain is off by
orders of magnitude), for tests/semi_active_fmu.rs: the divergence it causes names the
element and the FMU."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class HugeForce(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.force_n = 1.0e9 if current_time >= 0.3 else -1000.0 * self.rate_m_s
        return True
