"""A damper FMU whose instantiation fails (its class raises), for tests/semi_active_fmu.rs."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class FailingInit(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))
        if kwargs.get("instance_name") != "dummyInstance":  # pythonfmu builds with this name
            raise RuntimeError("no licence for the damper model")

    def do_step(self, current_time, step_size):
        self.force_n = -1000.0 * self.rate_m_s
        return True
