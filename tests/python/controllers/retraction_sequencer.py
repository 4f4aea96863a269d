"""Third-party retraction sequencer for the seed-001 pile-driver drive, written for pythonfmu.

Does outside the drive what the drive does with strategy = 1, 2 or 3 (src/models/pile_luffing_drive.rs,
src/components/retraction_profile.rs; seed 001 eq. 36-37 with the assumed smooth start/stop):
the drive runs with strategy = 0 and takes front.command / rear.command from this FMU.

  latches at a communication point t: a started pair is done when its stroke position
  <= done_tolerance; the first pair(s) of the strategy start at t >= start_delay, the second when
  the first are done (1: rear then front, 2: front then rear, 3: both at once);
  opening = smoothstep((t - t_start)/tau) * sqrt(max(0, x - done_tolerance/2) / (v tau)), <= 1.

The master holds the command over a step; do_step(t, h) (Gauss-Seidel: after the mechanics,
before the drive, with the piston motion at t + h as the drive gets it) outputs the opening at
the middle of the step, with the stroke position extrapolated by the held velocity as the drive
extrapolates it."""

import math

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real


class RetractionSequencer(Fmi2Slave):
    author = "crane_fmu tests"
    description = "Retraction strategies 1-3 of the seed-001 luffing drive as external valve commands"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.x = [3.84, 2.17]
        self.v = [0.0, 0.0]
        self.cmd = [0.0, 0.0]
        self.strategy = 2
        self.delay = 1.0
        self.tau = 2.0
        self.speed = [0.0468, 0.0426]
        self.tol = 1e-3
        self.t_start = [math.nan, math.nan]
        self.done = [False, False]
        reg = self.register_variable
        inp, par, out = Fmi2Causality.input, Fmi2Causality.parameter, Fmi2Causality.output
        fix = Fmi2Variability.fixed

        def item(lst, i, name, causality, description, variability=None):
            kw = {"causality": causality, "description": description, "getter": lambda: lst[i]}
            if causality != out:
                kw["setter"] = lambda val: lst.__setitem__(i, val)
            else:
                kw["initial"] = Fmi2Initial.exact
            if variability is not None:
                kw["variability"] = variability
            reg(Real(name, **kw))

        for i, p in enumerate(("front", "rear")):
            item(self.x, i, f"{p}.position", inp, f"Planar {p} stroke position [m]")
            item(self.v, i, f"{p}.velocity", inp, f"Planar {p} stroke rate [m/s]")
            item(self.speed, i, f"{p}.speed", par, f"Uniform retraction speed of the {p} pair [m/s]", fix)
            item(self.cmd, i, f"{p}.command", out, f"Opening of the {p} valve section (positive retracting)")
        reg(Integer("sequencer.strategy", causality=par, variability=fix, description="1 rear first, 2 front first, 3 both",
                    getter=lambda: self.strategy, setter=lambda val: setattr(self, "strategy", int(val))))
        for name, attr, d in (("start_delay", "delay", "Delay before the first section opens [s]"),
                              ("ramp_time", "tau", "Smooth start/stop time constant [s]"),
                              ("done_tolerance", "tol", "Remaining stroke at which a pair counts as retracted [m]")):
            reg(Real(name, causality=par, variability=fix, description=d, getter=lambda a=attr: getattr(self, a),
                     setter=lambda val, a=attr: setattr(self, a, val)))

    def _latch(self, t):
        for i in range(2):
            if not math.isnan(self.t_start[i]) and not self.done[i] and t > self.t_start[i] and self.x[i] <= self.tol:
                self.done[i] = True
        first, second = {1: ([1], [0]), 2: ([0], [1])}.get(self.strategy, ([0, 1], []))
        if t >= self.delay:
            for i in first:
                if math.isnan(self.t_start[i]):
                    self.t_start[i] = max(t, self.delay)
        if all(self.done[i] for i in first):
            for i in second:
                if math.isnan(self.t_start[i]):
                    self.t_start[i] = t

    def _opening(self, i, t, x):
        if self.done[i] or not (t >= self.t_start[i]):
            return 0.0
        s = min(1.0, max(0.0, (t - self.t_start[i]) / self.tau))
        up = s * s * (3.0 - 2.0 * s)
        down = math.sqrt(min(1.0, max(0.0, x - 0.5 * self.tol) / (self.speed[i] * self.tau)))
        return up * down

    def do_step(self, current_time, step_size):
        self._latch(current_time)
        tm = current_time + 0.5 * step_size
        self.cmd[:] = [self._opening(i, tm, self.x[i] + self.v[i] * 0.5 * step_size) for i in range(2)]
        return True
