//! Monolithic reference of the seed-003 auger-driller luffing system.
//!
//! The co-simulation couples the mechanics FMU ([`AugerMechanics`]) and the drive FMU
//! ([`AugerDrive`]) through the cylinder force and the piston motion, held constant over each
//! communication step. This module assembles the *same* component equations into one ODE
//! with the 8 states `y = [θ, ω, ψ1..ψ6]` (ψ: the drive's oil states, the pipe pressures while
//! no volume cavitates) and integrates it with [`Rosenbrock23`] at a tight
//! tolerance, so the difference between a co-simulation and this reference is the coupling
//! error (plus the FMUs' own integration error at their tolerance).
//!
//! Coupling inside the reference, exact at every time:
//! * cylinder force `F = drive.force(p, v)` with piston velocity `v = h(θ)·ω` (the force has
//!   direct feedthrough of `v` through the friction term);
//! * piston position `x = l(θ) − l_min` from the mechanics kinematics (the drive FMU
//!   extrapolates it linearly from the communication point);
//! * valve command 1;
//! * the directional-valve closing latch is located in continuous time: the crossing of
//!   `valve.close_angle` is found to [`LATCH_TIME_TOLERANCE`] and the latch is set at that
//!   time (the drive FMU only checks `boom.angle` at communication points). The end of the
//!   opening ramp and the start and end of the closing ramp are integrator breakpoints.
//!
//! The integrator does not stop at output points: it steps freely between breakpoints and
//! the output grid is filled from its continuous extension (the ode23s interpolant,
//! [`DenseStep`]). The step that crosses `valve.close_angle` is the exception: the crossing
//! is located on that step's interpolant, then refined by Newton iterations on the
//! integrated solution (each iterate integrated from the step's start, stopping exactly
//! there) to [`LATCH_TIME_TOLERANCE`].

use crate::fmi::model::{Model, Values};
use crate::models::auger_drive::{self, AugerDrive, DriveInputs};
use crate::models::auger_mechanics::{self, AugerMechanics};
use crate::solver::{DenseStep, Rosenbrock23, SolveError, Tolerances};
use nalgebra::{SMatrix, SVector, Vector2};
use std::io::Write;

/// State vector of the monolithic system: θ, ω, p1..p6.
pub type State = SVector<f64, 8>;

/// Tolerance of the valve-closing crossing time (bisection on the interpolant, then the
/// Newton refinement on the integrated solution) [s].
pub const LATCH_TIME_TOLERANCE: f64 = 1e-8;

/// Time series of the reference on its output grid (`time[k] = k·output_dt`, last point at
/// the stop time), plus the latch time.
#[derive(Clone, Debug, Default)]
pub struct ReferenceResult {
    pub time: Vec<f64>,
    /// Boom angle θ [rad].
    pub angle: Vec<f64>,
    /// Boom angular velocity ω [rad/s].
    pub angular_velocity: Vec<f64>,
    /// Cylinder force from the drive, `p3·A_cap − p4·A_ann − r_f·v` [N].
    pub force: Vec<f64>,
    /// Piston velocity `h(θ)·ω` [m/s].
    pub velocity: Vec<f64>,
    /// Piston position `l(θ) − l_min` [m].
    pub position: Vec<f64>,
    /// Pipe pressures p1..p6 [Pa gauge]; `pressures[2]` is the cap pressure p3.
    pub pressures: [Vec<f64>; 6],
    /// Magnitude of the joint-A constraint force [N].
    pub joint_a: Vec<f64>,
    /// Time at which the boom reached `valve.close_angle` and the valve started closing
    /// (`None`: not reached, or `valve.auto_close` false).
    pub latch_time: Option<f64>,
    /// Integrator statistics (accepted, rejected steps).
    pub n_steps: u64,
    pub n_rejected: u64,
}

/// Column names of [`ReferenceResult::write_csv`] (FMU variable names where one exists).
pub const CSV_COLUMNS: [&str; 13] = [
    "time",
    "boom.angle",
    "boom.angular_velocity",
    "cylinder.force",
    "cylinder.velocity",
    "cylinder.position",
    "pump.pressure",
    "pipe2.pressure",
    "cylinder.cap_pressure",
    "cylinder.rod_pressure",
    "pipe5.pressure",
    "pipe6.pressure",
    "jointA.force",
];

impl ReferenceResult {
    pub fn len(&self) -> usize {
        self.time.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// Row `k` in the order of [`CSV_COLUMNS`].
    pub fn row(&self, k: usize) -> [f64; 13] {
        let p = &self.pressures;
        [
            self.time[k],
            self.angle[k],
            self.angular_velocity[k],
            self.force[k],
            self.velocity[k],
            self.position[k],
            p[0][k],
            p[1][k],
            p[2][k],
            p[3][k],
            p[4][k],
            p[5][k],
            self.joint_a[k],
        ]
    }
    /// CSV with a header row of [`CSV_COLUMNS`]; SI units.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "{}", CSV_COLUMNS.join(","))?;
        for k in 0..self.len() {
            let r = self.row(k);
            let s: Vec<String> = r.iter().map(|x| format!("{:.12e}", x)).collect();
            writeln!(w, "{}", s.join(","))?;
        }
        Ok(())
    }
    /// Largest cap pressure p3 [Pa].
    pub fn peak_cap_pressure(&self) -> f64 {
        self.pressures[2].iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }
    /// Largest joint-A force [N].
    pub fn peak_joint_a(&self) -> f64 {
        self.joint_a.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The assembled 8-state system.
pub struct Seed003System {
    pub mech: AugerMechanics,
    pub drive: AugerDrive,
    pub l_min: f64,
    pub command: f64,
}

/// Derived quantities at one state.
#[derive(Clone, Copy, Debug)]
pub struct Coupled {
    pub force: f64,
    pub velocity: f64,
    pub position: f64,
    pub alpha: f64,
    pub joint_a: Vector2<f64>,
    pub lever_arm: f64,
    pub gravity_moment: f64,
}

impl Seed003System {
    /// The drive's oil states ψ1..ψ6 in `y` (pressures while liquid; `AugerDrive::pressures_of`).
    fn pressures(y: &State) -> SVector<f64, 6> {
        SVector::<f64, 6>::from_column_slice(&y.as_slice()[2..8])
    }

    /// Coupling quantities at state `y` (no time dependence).
    pub fn coupled(&self, y: &State) -> Coupled {
        let (theta, omega) = (y[0], y[1]);
        let k = self.mech.geometry().cylinder(theta);
        let velocity = k.lever_arm * omega;
        let position = k.length - self.l_min;
        let force = self.drive.force(&Self::pressures(y), velocity);
        let s = self.mech.evaluate(theta, omega, force);
        Coupled { force, velocity, position, alpha: s.alpha, joint_a: s.joint_a, lever_arm: s.lever_arm, gravity_moment: s.gravity_moment }
    }

    /// Right-hand side of the monolithic ODE at time `t`.
    pub fn rhs(&self, t: f64, y: &State) -> State {
        // The quantities of `coupled`, with the cylinder kinematics evaluated once.
        let (theta, omega) = (y[0], y[1]);
        let k = self.mech.geometry().cylinder(theta);
        let velocity = k.lever_arm * omega;
        let position = k.length - self.l_min;
        let p = Self::pressures(y);
        let force = self.drive.force(&p, velocity);
        let alpha = self.mech.alpha_with(theta, omega, force, &k);
        let inp = DriveInputs { velocity, position, command: self.command };
        let dp = self.drive.rhs(t, &p, &inp, position);
        let mut out = State::zeros();
        out[0] = omega;
        out[1] = alpha;
        for i in 0..6 {
            out[2 + i] = dp[i];
        }
        out
    }

    /// Analytic ∂f/∂y of [`rhs`](Self::rhs) at `(t, y)`, assembled from the two models'
    /// Jacobians and the coupling (force F(p3, p4, v), piston velocity v = h(θ)·ω, position
    /// x = l(θ) − l_min), and ∂f/∂t (the directional valve's ramps; the rest is autonomous).
    pub fn jacobian(&self, t: f64, y: &State) -> (SMatrix<f64, 8, 8>, State) {
        let (theta, omega) = (y[0], y[1]);
        let geo = self.mech.geometry();
        let k = geo.cylinder(theta);
        let h = k.lever_arm;
        let dh = geo.lever_arm_slope(&k);
        let velocity = h * omega;
        let position = k.length - self.l_min;
        let force = self.drive.force(&Self::pressures(y), velocity);
        let cyl = self.drive.cylinder();
        // mechanics at fixed force; ∂α/∂F from the force-rate column (dF/dt = 1)
        let (jm, d_alpha_df) = self.mech.jacobian(&Vector2::new(theta, omega), force, 1.0);
        let a_f = d_alpha_df[1];
        let (f_th, f_om) = (-cyl.friction * dh * omega, -cyl.friction * h);
        let inp = DriveInputs { velocity, position, command: self.command };
        let jd = self.drive.jacobian(t, &Self::pressures(y), &inp, position);
        let mut j = SMatrix::<f64, 8, 8>::zeros();
        let mut ft = State::zeros();
        j[(0, 1)] = 1.0;
        j[(1, 0)] = jm[(1, 0)] + a_f * f_th;
        j[(1, 1)] = jm[(1, 1)] + a_f * f_om;
        let sp = self.drive.pressure_slopes(&Self::pressures(y));
        j[(1, 4)] = a_f * cyl.cap_area() * sp[2];
        j[(1, 5)] = -a_f * cyl.annulus_area() * sp[3];
        for i in 0..6 {
            j[(2 + i, 0)] = jd.dv[i] * dh * omega + jd.dx[i] * h;
            j[(2 + i, 1)] = jd.dv[i] * h;
            for m in 0..6 {
                j[(2 + i, 2 + m)] = jd.dp[(i, m)];
            }
            ft[2 + i] = jd.dt[i];
        }
        (j, ft)
    }

    /// Integrate from `t0` to `t1`, stopping exactly at every breakpoint inside the interval
    /// (analytic Jacobian and ∂f/∂t).
    fn integrate(&self, solver: &mut Rosenbrock23<8>, t0: f64, t1: f64, y: &mut State, breakpoints: &[f64]) -> Result<(), (SolveError, f64)> {
        let mut f = |t: f64, y: &State| self.rhs(t, y);
        let mut jac = |_: &mut _, t: f64, y: &State, _: &State, _: f64| self.jacobian(t, y);
        let mut t = t0;
        for &b in breakpoints {
            if b > t && b < t1 {
                solver.integrate_with_jacobian(&mut f, &mut jac, t, b, y)?;
                t = b;
            }
        }
        solver.integrate_with_jacobian(&mut f, &mut jac, t, t1, y)
    }

    /// Integrate from `t0` to `t1` without stopping at output points; `on_step` receives each
    /// accepted step with its continuous extension (see
    /// [`Rosenbrock23::integrate_dense_with_jacobian`]).
    fn integrate_dense<C: FnMut(&DenseStep<8>) -> bool>(&self, solver: &mut Rosenbrock23<8>, t0: f64, t1: f64, y: &mut State, on_step: &mut C) -> Result<Option<DenseStep<8>>, (SolveError, f64)> {
        let mut f = |t: f64, y: &State| self.rhs(t, y);
        let mut jac = |_: &mut _, t: f64, y: &State, _: &State, _: f64| self.jacobian(t, y);
        solver.integrate_dense_with_jacobian(&mut f, &mut jac, t0, t1, y, on_step)
    }
}

/// Monolithic reference of the seed-003 system from the two FMUs' parameter values
/// (`Values::from_table(auger_mechanics::VARIABLES)` and `..auger_drive::VARIABLES`, possibly
/// modified), from 0 to `stop_time`, relative tolerance `rtol`, output every `output_dt`.
///
/// Initial state as in the co-simulation: pressures at `initial_pressure`, the boom settled on
/// its transport rest under the initial cylinder force (mechanics `initialize`).
///
/// Panics when the parameters are rejected by the models or the integrator fails (a
/// reference that cannot be computed is a bug to be seen, not a value to be used).
pub fn seed003_reference(mech_values: &Values, drive_values: &Values, stop_time: f64, rtol: f64, output_dt: f64) -> ReferenceResult {
    assert!(stop_time > 0.0 && output_dt > 0.0 && rtol > 0.0);
    let mut mech = AugerMechanics::new(mech_values).expect("mechanics parameters");
    // The drive's stroke is the mechanics' calculated one, as a master copies it by name.
    let mut drive_values = drive_values.clone();
    drive_values.set_real(auger_drive::vr::STROKE, mech.stroke());
    let drive_values = &drive_values;
    let mut drive = AugerDrive::new(drive_values).expect("drive parameters");
    let close_angle = drive_values.real(auger_drive::vr::CLOSE_ANGLE);
    let close_time = drive_values.real(auger_drive::vr::CLOSE_TIME);
    let auto_close = drive_values.boolean(auger_drive::vr::AUTO_CLOSE);
    let command = drive_values.real(auger_drive::vr::COMMAND).clamp(-1.0, 1.0);

    // Initial state as the co-simulation master's initial exchange: the drive's force at its
    // initial pressures and zero velocity settles the boom on its rest (mechanics
    // `initialize`), then the drive is initialised with the resulting piston motion and angle
    // (start of its valve ramps, latch check at t = 0).
    let f0 = drive.force(&drive.oil_states(), 0.0);
    let mut mv = mech_values.clone();
    mv.set_real(auger_mechanics::vr::FORCE, f0);
    mech.initialize(0.0, &mut mv).expect("mechanics initialisation");
    let y_mech = mech.state();
    let mut dv = drive_values.clone();
    dv.set_real(auger_drive::vr::VELOCITY, mv.real(auger_mechanics::vr::VELOCITY));
    dv.set_real(auger_drive::vr::POSITION, mv.real(auger_mechanics::vr::POSITION));
    dv.set_real(auger_drive::vr::ANGLE, y_mech[0]);
    drive.initialize(0.0, &mut dv).expect("drive initialisation");
    let p0 = drive.oil_states();
    let mut y = State::zeros();
    y[0] = y_mech[0];
    y[1] = y_mech[1];
    for i in 0..6 {
        y[2 + i] = p0[i];
    }

    let l_min = mech.retracted_length();
    // `initialize` latched already if the boom starts at or beyond the closing angle.
    let mut latch_time = if auto_close && y[0] >= close_angle { Some(0.0) } else { None };
    let mut sys = Seed003System { mech, drive, l_min, command };

    let tol = Tolerances::from_nominal(rtol, [1.0, 0.01, 1e6, 1e6, 1e6, 1e6, 1e6, 1e6]);
    let mut solver = Rosenbrock23::<8>::new(tol, 0.05);
    solver.max_steps = 10_000_000;

    let n_out = (stop_time / output_dt - 1e-9).ceil() as usize;
    let mut res = ReferenceResult::default();
    let push = |res: &mut ReferenceResult, sys: &Seed003System, t: f64, y: &State| {
        let c = sys.coupled(y);
        res.time.push(t);
        res.angle.push(y[0]);
        res.angular_velocity.push(y[1]);
        res.force.push(c.force);
        res.velocity.push(c.velocity);
        res.position.push(c.position);
        let p = sys.drive.pressures_of(&Seed003System::pressures(y));
        for i in 0..6 {
            res.pressures[i].push(p[i]);
        }
        res.joint_a.push(c.joint_a.norm());
    };
    push(&mut res, &sys, 0.0, &y);

    // Integrate freely between the breakpoints of the valve ramps (end of the opening ramp,
    // start and end of the closing ramp), filling the output grid from the integrator's
    // continuous extension.
    let grid = |k: usize| if k == n_out { stop_time } else { k as f64 * output_dt };
    let open_end = drive_values.real(auger_drive::vr::OPEN_TIME);
    let mut next_k = 1usize;
    let mut t = 0.0;
    while t < stop_time {
        let mut seg_end = stop_time;
        if open_end > t && open_end < seg_end {
            seg_end = open_end;
        }
        if let Some(tl) = latch_time {
            let b = tl + close_time;
            if b > t && b < seg_end {
                seg_end = b;
            }
        }
        let watch = auto_close && latch_time.is_none();
        let hit = {
            let mut on_step = |st: &DenseStep<8>| {
                if watch && st.y1[0] >= close_angle {
                    return true; // the grid points of this step are filled after the latch
                }
                while next_k <= n_out && grid(next_k) <= st.t1 {
                    push(&mut res, &sys, grid(next_k), &st.eval(grid(next_k)));
                    next_k += 1;
                }
                false
            };
            sys.integrate_dense(&mut solver, t, seg_end, &mut y, &mut on_step).unwrap_or_else(fail)
        };
        let Some(st) = hit else {
            t = seg_end;
            continue;
        };
        // The boom crossed the closing angle in this step: locate the crossing on the
        // interpolant, then refine it on the integrated solution (Newton on θ(t) − θ_close,
        // dθ/dt = ω, each iterate integrated from the step's start, stopping exactly there).
        let (mut lo, mut hi) = (st.t0, st.t1);
        while hi - lo > LATCH_TIME_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            if st.eval(mid)[0] >= close_angle {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let mut tl = 0.5 * (lo + hi);
        let base = solver.clone();
        let (mut s, mut yl) = (base.clone(), st.y0);
        for iteration in 0..8 {
            s = base.clone();
            yl = st.y0;
            sys.integrate(&mut s, st.t0, tl, &mut yl, &[]).unwrap_or_else(fail);
            let dt = if yl[1] > 0.0 { -(yl[0] - close_angle) / yl[1] } else { 0.0 };
            let t_new = (tl + dt).clamp(st.t0, st.t1);
            if (t_new - tl).abs() <= LATCH_TIME_TOLERANCE || iteration == 7 {
                break; // (tl, yl) stay a consistent pair
            }
            tl = t_new;
        }
        // Grid points before the latch from the latch-free step.
        while next_k <= n_out && grid(next_k) <= tl {
            push(&mut res, &sys, grid(next_k), &st.eval(grid(next_k)));
            next_k += 1;
        }
        sys.drive.update_latch(tl, close_angle);
        latch_time = Some(tl);
        y = yl;
        solver = s;
        t = tl;
    }
    assert_eq!(next_k, n_out + 1, "seed-003 reference: output grid not filled");
    res.latch_time = latch_time;
    res.n_steps = solver.n_steps;
    res.n_rejected = solver.n_rejected;
    res
}

fn fail<T>((e, t): (SolveError, f64)) -> T {
    panic!("seed-003 reference: {} (t = {} s)", e, t)
}

/// [`seed003_reference`] with the FMUs' default parameters.
pub fn seed003_reference_default(stop_time: f64, rtol: f64, output_dt: f64) -> ReferenceResult {
    seed003_reference(&Values::from_table(auger_mechanics::VARIABLES), &Values::from_table(auger_drive::VARIABLES), stop_time, rtol, output_dt)
}
