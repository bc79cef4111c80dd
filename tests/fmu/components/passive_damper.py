"""A passive damper as an FMI 2.0 co-simulation FMU (pythonfmu), for tests/semi_active_fmu.rs:
force_n = -c rate_m_s (on the child along the extension)."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class PassiveDamper(Fmi2Slave):
    author = "truckride tests"
    description = "force_n = -c rate_m_s"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.c = 1000.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(
            Real("c", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
        )
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.force_n = -self.c * self.rate_m_s
        return True
