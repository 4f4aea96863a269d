//! Building the seed-002 slewing crane from its parameters (seed Section 6, Table 1): the
//! in-plane static state of the tied boom (boom angle for the loaded radius, tie force, axial
//! compression), the lateral cantilever on the deflected radius profile (optional geometric
//! stiffness), the superstructure inertia and the rope; then the static equilibrium at rest.

use super::equations::{Scratch, System};
use super::jacobian::JacWs;
use super::{vr, SlewingMechanics};
use crate::components::elastic_rope::ElasticRope;
use crate::components::slew_profile::TrapezoidProfile;
use crate::components::tied_boom::TiedBoom;
use crate::components::timoshenko_beam::{lowest_frequency, BandCholesky, BeamSection, Cantilever};
use crate::fmi::model::Values;
use crate::portable_math::PortableMath;
use crate::solver::Rosenbrock23Dyn;
use nalgebra::{DMatrix, DVector};

impl SlewingMechanics {
    pub fn new(v: &Values) -> Result<Self, String> {
        let n_el = v.integer(vr::ELEMENTS);
        if !(1..=64).contains(&n_el) {
            return Err(format!("boom.elements = {} is outside its range [1, 64]", n_el));
        }
        let length = v.real(vr::BOOM_LENGTH);
        let foot_r = v.real(vr::FOOT_R);
        let radius = v.real(vr::LOAD_RADIUS);
        let reach = radius - foot_r;
        if !(reach > 0.0 && reach < length) {
            return Err(format!("load.radius = {} m must lie between boom.foot_radius = {} m and foot radius + boom.length = {} m", radius, foot_r, foot_r + length));
        }
        let section = BeamSection {
            youngs_modulus: v.real(vr::BOOM_E),
            shear_modulus: v.real(vr::BOOM_G),
            second_moment: v.real(vr::BOOM_I),
            shear_area: v.real(vr::BOOM_AS),
            mass_per_length: v.real(vr::BOOM_MU),
        };
        let section_in = BeamSection { second_moment: v.real(vr::BOOM_I_IN), shear_area: v.real(vr::BOOM_AS_IN), ..section };
        let gravity = v.real(vr::GRAVITY);
        let weight = (v.real(vr::LOAD_M) + v.real(vr::HOOK_M)) * gravity;
        let foot = [foot_r, v.real(vr::FOOT_H)];
        let mast = [v.real(vr::MAST_R), v.real(vr::MAST_H)];
        // In-plane static state: the boom angle is iterated so that the deflected tip (boom
        // weight, load hanging vertically, tie and axial elasticity) lies at load.radius.
        let mut reach = reach;
        let mut solved = None;
        for _ in 0..50 {
            if !(reach > 0.0 && reach < length) {
                return Err(format!("no boom angle puts the loaded tip at load.radius = {} m", radius));
            }
            let tb = TiedBoom::new(section_in, length, n_el as usize, reach / length, foot, mast, v.real(vr::TIE_A), v.real(vr::TIE_E), v.real(vr::BOOM_A));
            let st = tb.static_state(gravity, [0.0, -weight])?;
            let err = radius - (foot_r + reach + st.tip_displacement[0]);
            let done = err.abs() < 1e-10 * radius;
            solved = Some((tb, st));
            if done {
                break;
            }
            reach += err;
        }
        let (inplane, inplane_state) = solved.ok_or("in-plane static state not solved")?;
        if !(inplane_state.tie_force > 0.0) {
            return Err(format!("the ties would be in compression ({:.0} N): move mast.head_radius/head_height behind and above the boom", inplane_state.tie_force));
        }
        let (a_tie, _) = inplane.tie_projections();
        if a_tie.abs() < 1e-3 {
            return Err("the ties run along the boom axis and cannot hold it".into());
        }
        let cos_b = reach / length;
        let sin_b = (1.0 - cos_b * cos_b).sqrt();
        let boom_angle = sin_b.libm_atan2(cos_b);
        let mut beam = Cantilever::with_radius_profile(section, length, n_el as usize, &inplane.radius_profile(foot_r, &inplane_state));
        // static axial compression along the boom: at the tip −(T t̂ + (0, −W))·ê, growing with
        // the boom's own weight towards the foot
        let t_dir = inplane.tie_dir;
        let n_tip = -(inplane_state.tie_force * (t_dir[0] * cos_b + t_dir[1] * sin_b)) + weight * sin_b;
        let mu_g = v.real(vr::BOOM_MU) * gravity * sin_b;
        let le = length / n_el as f64;
        let axial_foot = n_tip + mu_g * length;
        if v.boolean(vr::GEOM) {
            let comp: Vec<f64> = (0..n_el as usize).map(|e| n_tip + mu_g * (length - (e as f64 + 0.5) * le)).collect();
            beam.add_geometric_stiffness(&comp, inplane_state.tie_force / inplane.tie_length);
        }
        let inplane_frequency = inplane.first_frequency()?;
        let lateral_frequency = lowest_frequency(&beam.stiffness, &beam.mass)?;
        let chol = BandCholesky::new(&beam.mass)?;
        let mut g = beam.coupling.clone();
        chol.solve(&mut g);
        let cg: f64 = beam.coupling.iter().zip(&g).map(|(a, b)| a * b).sum();
        let j_super = v.real(vr::SUPER_M) * v.real(vr::SUPER_RG).powi(2) + v.real(vr::CW_M) * v.real(vr::CW_R).powi(2);
        let j_eff0 = j_super + beam.slew_inertia - cg;
        if !(j_eff0 > 0.0) {
            return Err("superstructure.mass and radius_of_gyration give no rigid slewing inertia".into());
        }
        let l0 = v.real(vr::ROPE_L);
        // seed 002 rounds the slack kink over 1 N (differenced rope Jacobian)
        let rope = ElasticRope::new(l0, v.real(vr::ROPE_A), v.real(vr::ROPE_E), v.real(vr::ROPE_D)).with_slack_width(1.0);
        let forcing = if v.boolean(vr::FORCING) {
            Some(TrapezoidProfile { speed: v.real(vr::F_SPEED), ramp: v.real(vr::F_RAMP), start: v.real(vr::F_START), brake: v.real(vr::F_BRAKE) })
        } else {
            None
        };
        let nq = beam.dofs();
        let sys = System {
            chol,
            g,
            j_eff0,
            j_super,
            mass: v.real(vr::LOAD_M) + v.real(vr::HOOK_M),
            rope,
            gear: v.real(vr::GEAR),
            gravity,
            tip_radius: radius,
            tip_height: v.real(vr::FOOT_H) + length * sin_b + inplane_state.tip_displacement[1],
            damping: v.real(vr::BOOM_DAMP),
            forcing,
            beam,
            inplane,
            inplane_state,
            boom_angle,
            axial_foot,
            inplane_frequency,
            lateral_frequency,
        };
        // tolerance scales: φ 1 rad, w 10 mm, θ 1 mrad, load 0.1 m; rates 0.01
        let mut nominal = vec![1.0];
        for _ in 0..n_el {
            nominal.extend_from_slice(&[0.01, 1e-3]);
        }
        nominal.extend_from_slice(&[0.1, 0.1, 0.1]);
        let nominal_v: Vec<f64> = nominal.iter().map(|x| x * 0.1).collect();
        nominal.extend(nominal_v);
        let n = nominal.len();
        let solver = Rosenbrock23Dyn::new(v.real(vr::RTOL), &nominal, 0.05).with_second_order(n / 2);
        let jac = JacWs::new(&sys)?;
        let mut me = SlewingMechanics {
            jac,
            structured: v.boolean(vr::STRUCTURED),
            out: DVector::zeros(n),
            sc: Scratch { rq: vec![0.0; nq], u: vec![0.0; nq], tmp: vec![0.0; nq], tmp2: vec![0.0; nq] },
            y: DVector::zeros(n),
            solver,
            offsets: (v.real(vr::OFFSET_R), v.real(vr::OFFSET_T)),
            sys,
        };
        me.y = me.static_state(v.real(vr::TIP_FORCE))?;
        Ok(me)
    }

    /// Static equilibrium at rest under gravity, load and the tip force (Newton, numerical
    /// Jacobian), then the initial load offsets.
    pub fn static_state(&mut self, f_tip: f64) -> Result<DVector<f64>, String> {
        let np = self.sys.npos();
        let n = 2 * np;
        let nq = self.sys.nq();
        let mut y = DVector::zeros(n);
        let w = self.sys.mass * self.sys.gravity;
        y[1 + nq] = self.sys.tip_radius;
        y[3 + nq] = self.sys.tip_height - self.sys.rope.static_length(w);
        // unknowns: q and the load position (φ is free: no static stiffness)
        let m = nq + 3;
        let mut out = vec![0.0; n];
        let mut sc = self.sc.clone();
        let mut sys = self.sys.clone();
        sys.forcing = None;
        let resid = |y: &DVector<f64>, r: &mut DVector<f64>, sc: &mut Scratch, out: &mut Vec<f64>| {
            // residual = accelerations of q and load with the mass matrix applied back: use the
            // forces directly (R_q and load forces at rest)
            let _ = sys.rhs(sc, 0.0, y.as_slice(), 0.0, f_tip, out);
            for i in 0..nq {
                r[i] = sc.rq[i];
            }
            for k in 0..3 {
                r[nq + k] = out[np + 1 + nq + k] * sys.mass;
            }
        };
        let mut r = DVector::zeros(m);
        let mut rp = DVector::zeros(m);
        for _ in 0..30 {
            resid(&y, &mut r, &mut sc, &mut out);
            let scale = w.max(1.0);
            if r.amax() < 1e-9 * scale {
                break;
            }
            let mut jac = DMatrix::zeros(m, m);
            for j in 0..m {
                let idx = 1 + j;
                let h = 1e-7 * y[idx].abs().max(1e-3);
                let keep = y[idx];
                y[idx] = keep + h;
                resid(&y, &mut rp, &mut sc, &mut out);
                y[idx] = keep;
                jac.set_column(j, &((&rp - &r) / h));
            }
            let dx = jac.lu().solve(&r).ok_or("static equilibrium: singular Jacobian")?;
            for j in 0..m {
                y[1 + j] -= dx[j];
            }
        }
        resid(&y, &mut r, &mut sc, &mut out);
        if !(r.amax() < 1e-6 * w.max(1.0)) {
            return Err(format!("static equilibrium not found (residual {:e} N)", r.amax()));
        }
        y[1 + nq] += self.offsets.0;
        y[2 + nq] += self.offsets.1;
        Ok(y)
    }
}
