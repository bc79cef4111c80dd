"""A damper FMU whose step fails at t >= 0.5 s (it logs why; pythonfmu returns Discard), for
tests/semi_active_fmu.rs."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Real
from pythonfmu.enums import Fmi2Status


class FailingStep(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rate_m_s = 0.0
        self.force_n = 0.0
        self.register_variable(Real("rate_m_s", causality=Fmi2Causality.input))
        self.register_variable(Real("force_n", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        if current_time >= 0.5:
            self.log("the valve model left its table", Fmi2Status.error)
            return False
        self.force_n = -1000.0 * self.rate_m_s
        return True
