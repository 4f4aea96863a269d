"""Third-party valve sequencer for the seed-003 auger luffing drive, written for pythonfmu.

Does what the drive's own latch does (src/models/auger_drive.rs, valve.auto_close), outside
the drive: valve.command = 1 (raise) until boom.angle reaches close_angle at a communication
point t_c, then a linear closing ramp 1 - (t - t_c)/close_time to 0. The drive (with
valve.auto_close = false) keeps its own opening ramp at the start of the run."""

import math

from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class ValveSequencer(Fmi2Slave):
    author = "crane_fmu tests"
    description = "Open the luffing valve, close it with a ramp when the boom reaches the target angle"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.angle = 0.0
        self.close_angle = math.pi / 2
        self.close_time = 0.5
        self.t_close = math.nan
        self.command = 1.0
        reg = self.register_variable
        reg(Real("boom.angle", causality=Fmi2Causality.input, description="Measured boom angle [rad]",
                 getter=lambda: self.angle, setter=lambda v: setattr(self, "angle", v)))
        reg(Real("valve.close_angle", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                 description="Angle at which the valve closes [rad]", getter=lambda: self.close_angle,
                 setter=lambda v: setattr(self, "close_angle", v)))
        reg(Real("valve.close_time", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                 description="Closing ramp [s]", getter=lambda: self.close_time,
                 setter=lambda v: setattr(self, "close_time", v)))
        reg(Real("valve.command", causality=Fmi2Causality.output, initial=Fmi2Initial.exact, description="Valve command (1 raise, 0 closed)",
                 getter=lambda: self.command))
        reg(Boolean("valve.latched", causality=Fmi2Causality.output, initial=Fmi2Initial.exact, variability=Fmi2Variability.discrete, description="Closing has started",
                    getter=lambda: not math.isnan(self.t_close)))

    def do_step(self, current_time, step_size):
        # the command computed here is held by the master over the drive's step that starts at
        # current_time (Gauss-Seidel: this FMU is stepped before the drive)
        if math.isnan(self.t_close) and self.angle >= self.close_angle:
            self.t_close = current_time
        if math.isnan(self.t_close):
            self.command = 1.0
        else:
            self.command = max(0.0, 1.0 - (current_time + step_size - self.t_close) / self.close_time)
        return True
