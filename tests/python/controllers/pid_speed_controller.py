"""Third-party PID slewing-speed controller for the seed-002 slewing drive, written for pythonfmu
(exported as an FMI 2.0 co-simulation FMU at test time).

Same law, gains and options as the drive FMU's built-in controller (src/components/pid_controller.rs,
src/models/slewing_drive.rs; seed 002 eqs. 44-46), but outside the drive:

    Omega = motor.speed / gear.ratio                                   [rad/s]
    xd    = k (w - Omega)              k = controller.error_gain       [controller units]
    s     = -k Omega  (derivative on the measurement; k (w - Omega) with derivative_on_error)
    z'    = (s - z) / T_f              filtered differentiator, d = (s - z) / T_f
    xi'   = g xd                       g: anti-windup gate (below)
    fR    = Kp (xd + xi / Tp + Tv d)  -> controller.external_force [N] on the drive's spool

Anti-windup as in the drive: with pump.clamp_displacement and controller.anti_windup, the
integral is gated by g = 1/2 - 1/2 tanh((|xs| - 0.99 x1max) / (0.005 x1max)) while the error
pushes the pump setting xs (drive output pump.setting) further towards its stop.

Discretisation: the master holds the inputs over a communication step, so over [t, t + h] xd is
constant, xi grows linearly and z relaxes exponentially: do_step integrates both exactly. The
output after do_step(t, h) is the exact mean of fR over that step, which the drive (stepped
after this FMU in a Gauss-Seidel sweep mechanics -> controller -> drive) holds over the same
interval: the drive's spool receives the same impulse as from the built-in controller, which
evaluates fR continuously with the same held inputs."""

import math

from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class PIDSpeedController(Fmi2Slave):
    author = "crane_fmu tests"
    description = "PID slewing-speed controller (seed 002 eqs. 44-46), derivative on the measured speed, anti-windup gate; output the regulating force on the control-valve spool"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.motor_speed = 0.0
        self.setpoint = 0.5 * math.pi / 30.0
        self.pump_setting = 0.0
        self.kp, self.tp, self.tv = 5.0, 0.10, 0.4
        self.k = 180.0 / math.pi
        self.tf = 0.01
        self.gear = 3500.0
        self.x1max = 43.62e-3
        self.d_on_error = False
        self.anti_windup = True
        self.clamp = False
        self.xi = 0.0
        self.z = 0.0
        self.force = 0.0
        reg = self.register_variable

        def real(name, attr, causality, description, variability=None, initial=None):
            kw = {"causality": causality, "description": description,
                  "getter": lambda: getattr(self, attr)}
            if causality != Fmi2Causality.output:
                kw["setter"] = lambda v: setattr(self, attr, v)
            if variability is not None:
                kw["variability"] = variability
            if initial is not None:
                kw["initial"] = initial
            reg(Real(name, **kw))

        def boolean(name, attr, description):
            reg(Boolean(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                        description=description, getter=lambda: getattr(self, attr),
                        setter=lambda v: setattr(self, attr, bool(v))))

        inp, par, out = Fmi2Causality.input, Fmi2Causality.parameter, Fmi2Causality.output
        tun, fix = Fmi2Variability.tunable, Fmi2Variability.fixed
        real("motor.speed", "motor_speed", inp, "Hydraulic-motor shaft speed from the mechanics FMU [rad/s]")
        real("controller.setpoint", "setpoint", inp, "Desired slewing speed w [rad/s]")
        real("pump.setting", "pump_setting", inp, "Regulator stroke xs from the drive FMU [m] (anti-windup)")
        real("controller.kp", "kp", par, "Kp [N per unit of xd]", tun)
        real("controller.tp", "tp", par, "Tp [s]", tun)
        real("controller.tv", "tv", par, "Tv [s]", tun)
        real("controller.error_gain", "k", par, "Error gain k [s/rad]", fix)
        real("controller.filter_time", "tf", par, "Derivative filter time constant T_f [s]", fix)
        real("gear.ratio", "gear", par, "Slewing-gear ratio i", fix)
        real("pump.max_stroke", "x1max", par, "Regulator stroke at full displacement x1max [m]", fix)
        boolean("controller.derivative_on_error", "d_on_error", "Differentiate the whole error instead of the measurement")
        boolean("controller.anti_windup", "anti_windup", "Gate the integral at the pump stop")
        boolean("pump.clamp_displacement", "clamp", "The drive's swash plate stops at x1max (anti-windup active)")
        real("controller.external_force", "force", out, "Regulating force fR on the control-valve spool [N] (mean over the last step)",
             initial=Fmi2Initial.exact)
        real("pid.integral", "xi", out, "Integral state xi", initial=Fmi2Initial.exact)
        real("pid.filter_state", "z", out, "Derivative filter state z", initial=Fmi2Initial.exact)

    def _signals(self):
        omega = self.motor_speed / self.gear
        xd = self.k * (self.setpoint - omega)
        s = xd if self.d_on_error else -self.k * omega
        return xd, s

    def _gate(self, xd):
        xs = self.pump_setting
        if self.clamp and self.anti_windup and xd * xs > 0.0:
            r = (abs(xs) - 0.99 * self.x1max) / (0.005 * self.x1max)
            return 0.5 - 0.5 * math.tanh(r)
        return 1.0

    def exit_initialization_mode(self):
        # filter on the current signal: no derivative kick at t = 0 (as the drive's initial state)
        xd, s = self._signals()
        self.z = s
        self.force = self.kp * (xd + self.xi / self.tp)

    def do_step(self, current_time, step_size):
        h = step_size
        xd, s = self._signals()
        g = self._gate(xd)
        decay = math.exp(-h / self.tf)
        xi_mean = self.xi + 0.5 * g * xd * h
        d_mean = (s - self.z) * (1.0 - decay) / h
        self.force = self.kp * (xd + xi_mean / self.tp + self.tv * d_mean)
        self.xi += g * xd * h
        self.z = s + (self.z - s) * decay
        return True
