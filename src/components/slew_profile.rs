//! Trapezoidal slewing-speed profile for "kinematic forcing" (seed 002, Fig. 7: assumed
//! profiles with equal acceleration and deceleration times of 2.0 s and 4.0 s): the speed rises
//! linearly from 0 at `start` to `speed` over `ramp`, holds, and falls linearly from `brake`
//! over `ramp`.

#[derive(Clone, Copy, Debug)]
pub struct TrapezoidProfile {
    pub speed: f64,
    pub ramp: f64,
    pub start: f64,
    pub brake: f64,
}

impl TrapezoidProfile {
    /// (speed [rad/s], acceleration [rad/s²]) at time `t`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let a = self.speed / self.ramp;
        let up = t - self.start;
        let down = t - self.brake;
        let rise = if up <= 0.0 { (0.0, 0.0) } else if up < self.ramp { (a * up, a) } else { (self.speed, 0.0) };
        let fall = if down <= 0.0 { (0.0, 0.0) } else if down < self.ramp { (a * down, a) } else { (self.speed, 0.0) };
        (rise.0 - fall.0, rise.1 - fall.1)
    }
}
