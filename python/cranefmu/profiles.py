"""Command profiles shared by the seed demos, their tests and the study files."""

from __future__ import annotations

import math


def trapezoid(th0: float, th1: float, rate: float, ta: float, t0: float = 1.0):
    """Desired angle w(t) [rad] from th0 to th1 with a trapezoidal rate profile: constant
    acceleration rate/ta for ta seconds, constant rate, symmetric braking; starts at t0."""
    d = th1 - th0
    sgn = math.copysign(1.0, d)
    if abs(d) < rate * ta:  # triangular profile: peak rate not reached
        rate = math.sqrt(abs(d) * rate / ta)
        ta = abs(d) / rate
    acc = rate / ta
    total = abs(d) / rate + ta

    def w(t: float) -> float:
        s = t - t0
        if s <= 0.0:
            return th0
        if s >= total:
            return th1
        if s < ta:
            return th0 + sgn * 0.5 * acc * s * s
        if s < total - ta:
            return th0 + sgn * (0.5 * rate * ta + rate * (s - ta))
        r = total - s
        return th1 - sgn * 0.5 * acc * r * r

    w.start, w.ramp, w.end_time = t0, ta, t0 + total  # ramp: shorter for a triangular profile
    return w
