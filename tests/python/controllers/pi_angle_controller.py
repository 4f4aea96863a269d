"""Third-party PI angle-position controller for the seed-000 crane luffing drive, written for
pythonfmu (exported as an FMI 2.0 co-simulation FMU at test time).

Same law and gains as the drive FMU's built-in controller (src/components/pi_controller.rs,
seed 000 eqs. 21-22), but outside the drive:

    e   = boom.desired_angle - boom.angle                       [rad]
    xi' = e, frozen while the command is saturated and e drives it further out (anti-windup)
    vy  = controller.gain * (e + xi / controller.reset_time)    [m of spool travel]
    valve.command = clamp(vy / valve.max_opening, -1, 1)        (normalised, as the drive wants)

The outputs are declared initial="exact" (pythonfmu writes no InitialUnknowns; their start
values are the true ones: zero error at the start). valve.command has direct feedthrough from boom.angle and boom.desired_angle: it is evaluated
from the current inputs and the integrator state whenever the master reads it. do_step
advances the integrator exactly (the error is held over the step, as the master holds it)."""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class PIAngleController(Fmi2Slave):
    author = "crane_fmu tests"
    description = "PI angle-position controller (seed 000 eqs. 21-22) with conditional anti-windup; output the normalised valve command"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.angle = 0.174_532_925_199_432_95
        self.desired = 0.174_532_925_199_432_95
        self.gain = 0.25
        self.reset_time = 5.0
        self.max_opening = 5e-3
        self.xi = 0.0
        reg = self.register_variable
        reg(Real("boom.angle", causality=Fmi2Causality.input, description="Measured boom angle [rad]",
                 getter=lambda: self.angle, setter=lambda v: setattr(self, "angle", v)))
        reg(Real("boom.desired_angle", causality=Fmi2Causality.input, description="Desired boom angle w(t) [rad]",
                 getter=lambda: self.desired, setter=lambda v: setattr(self, "desired", v)))
        reg(Real("controller.gain", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                 description="Kp [m/rad]", getter=lambda: self.gain, setter=lambda v: setattr(self, "gain", v)))
        reg(Real("controller.reset_time", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                 description="Tp [s]", getter=lambda: self.reset_time, setter=lambda v: setattr(self, "reset_time", v)))
        reg(Real("valve.max_opening", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                 description="Spool stroke xv_max [m]", getter=lambda: self.max_opening,
                 setter=lambda v: setattr(self, "max_opening", v)))
        reg(Real("valve.command", causality=Fmi2Causality.output, initial=Fmi2Initial.exact, description="Normalised spool command (-1..1)",
                 getter=self._command))
        reg(Real("controller.integrator", causality=Fmi2Causality.output, initial=Fmi2Initial.exact, description="Integrator state xi [rad s]",
                 getter=lambda: self.xi))

    def _vy(self, e, xi):
        return self.gain * (e + xi / self.reset_time)

    def _command(self):
        vy = self._vy(self.desired - self.angle, self.xi)
        return max(-1.0, min(1.0, vy / self.max_opening))

    def do_step(self, current_time, step_size):
        e = self.desired - self.angle
        lim = self.max_opening
        # conditional integration, exactly as the built-in controller: xi grows linearly with
        # the held error until the unlimited command reaches the limit (then it stops)
        u = self._vy(e, self.xi)
        if (u > lim and e > 0.0) or (u < -lim and e < 0.0):
            return True
        xi_end = self.xi + e * step_size
        if e > 0.0 and self._vy(e, xi_end) > lim:
            xi_end = (lim / self.gain - e) * self.reset_time
        elif e < 0.0 and self._vy(e, xi_end) < -lim:
            xi_end = (-lim / self.gain - e) * self.reset_time
        self.xi = xi_end
        return True
