//! Equations of motion of the seed-002 slewing crane (seed eqs. 22 and 50, Section 3): the
//! rigid superstructure (slewing angle φ), the lateral boom (Timoshenko cantilever, nodal q)
//! and the load on the hoist rope (x, y, z in the body frame), from Lagrange's equations with
//! the load rows and the boom rows eliminated analytically (one banded solve per right-hand
//! side). The rope is [`ElasticRope`] (tension-only spring, seed Section 6).

use crate::components::elastic_rope::ElasticRope;
use crate::components::slew_profile::TrapezoidProfile;
use crate::components::tied_boom::{InPlaneState, TiedBoom};
use crate::components::timoshenko_beam::{BandCholesky, BandMatrix, Cantilever};

/// Parameters and precomputed matrices (immutable during a run).
#[derive(Clone, Debug)]
pub struct System {
    pub beam: Cantilever,
    pub(super) chol: BandCholesky,
    /// M⁻¹c.
    pub(super) g: Vec<f64>,
    /// J_s + J_b − cᵀM⁻¹c: inertia about the axis that is not carried by the boom DOFs.
    pub(super) j_eff0: f64,
    pub j_super: f64,
    pub mass: f64,
    pub rope: ElasticRope,
    pub gear: f64,
    pub gravity: f64,
    pub tip_radius: f64,
    pub tip_height: f64,
    pub damping: f64,
    pub forcing: Option<TrapezoidProfile>,
    /// In-plane tied boom and its static state (solved before the run; sets the tip position
    /// and the deflected radius profile of the lateral problem).
    pub inplane: TiedBoom,
    pub inplane_state: InPlaneState,
    pub boom_angle: f64,
    pub axial_foot: f64,
    pub inplane_frequency: f64,
    pub lateral_frequency: f64,
}

/// Preallocated work vectors of the right-hand side.
#[derive(Clone, Debug)]
pub(super) struct Scratch {
    pub(super) rq: Vec<f64>,
    pub(super) u: Vec<f64>,
    pub(super) tmp: Vec<f64>,
    pub(super) tmp2: Vec<f64>,
}

/// Diagnostics of one right-hand-side evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Diag {
    pub alpha: f64,
    pub rope_force: f64,
    pub required_torque: f64,
}

/// The state `y = [φ, q, x, y, z | ω, q̇, ẋ, ẏ, ż]` by name (slewing angle, boom modal
/// coordinates, load position; then their rates).
pub(super) struct StateView<'a> {
    pub(super) q: &'a [f64],
    pub(super) x: f64,
    pub(super) yy: f64,
    pub(super) z: f64,
    pub(super) om: f64,
    pub(super) qd: &'a [f64],
    pub(super) xd: f64,
    pub(super) yd: f64,
    pub(super) zd: f64,
    pub(super) vel: &'a [f64],
}

impl System {
    #[inline]
    pub(super) fn view<'a>(&self, y: &'a [f64]) -> StateView<'a> {
        let nq = self.nq();
        let (pos, vel) = y.split_at(self.npos());
        StateView {
            q: &pos[1..1 + nq],
            x: pos[1 + nq],
            yy: pos[2 + nq],
            z: pos[3 + nq],
            om: vel[0],
            qd: &vel[1..1 + nq],
            xd: vel[1 + nq],
            yd: vel[2 + nq],
            zd: vel[3 + nq],
            vel,
        }
    }

    #[inline]
    pub fn nq(&self) -> usize {
        self.beam.dofs()
    }
    /// Number of positions (φ, q, x, y, z).
    #[inline]
    pub fn npos(&self) -> usize {
        self.nq() + 4
    }

    /// Right-hand side `ẏ = f(t, y)` for motor torque `torque` and tip force `f_tip`.
    #[inline]
    pub(super) fn rhs(&self, sc: &mut Scratch, t: f64, y: &[f64], torque: f64, f_tip: f64, out: &mut [f64]) -> Diag {
        let nq = self.nq();
        let np = self.npos();
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, vel } = self.view(y);
        let m = self.mass;
        let tip = self.beam.tip();
        // rope between the tip (R, w_tip, H) and the load
        let d = [x - self.tip_radius, yy - q[tip], z - self.tip_height];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let e = [d[0] / l, d[1] / l, d[2] / l];
        let ldot = e[0] * xd + e[1] * (yd - qd[tip]) + e[2] * zd;
        let tension = self.rope.tension(l, ldot);
        let f = [-tension * e[0], -tension * e[1], -tension * e[2]];
        // boom generalised forces: R_q = −Kq − βKq̇ + Ω²Mq + f
        BandMatrix::mul_pair_into(&self.beam.stiffness, &self.beam.mass, q, &mut sc.tmp, &mut sc.tmp2);
        for i in 0..nq {
            sc.rq[i] = -sc.tmp[i] + om * om * sc.tmp2[i];
        }
        if self.damping > 0.0 {
            self.beam.stiffness.mul_into(qd, &mut sc.tmp);
            for i in 0..nq {
                sc.rq[i] -= self.damping * sc.tmp[i];
            }
        }
        sc.rq[tip] += tension * e[1] + f_tip;
        let rx = m * (2.0 * om * yd + om * om * x) + f[0];
        let ry = m * (-2.0 * om * xd + om * om * yy) + f[1];
        let rz = f[2] - m * self.gravity;
        let (qmqd, qmq) = self.beam.mass.quad2(q, qd, q, q);
        let gyro = 2.0 * om * (qmqd + m * (x * xd + yy * yd));
        sc.u.copy_from_slice(&sc.rq);
        self.chol.solve(&mut sc.u);
        let cu: f64 = self.beam.coupling.iter().zip(&sc.u).map(|(a, b)| a * b).sum();
        let coef = self.j_eff0 + qmq;
        let rest = cu + x * ry - yy * rx + gyro;
        let (om_dot, alpha, req) = match &self.forcing {
            Some(p) => {
                let (_, a) = p.at(t);
                (a, a, (a * coef + rest) / self.gear)
            }
            None => {
                let a = (self.gear * torque - rest) / coef;
                (a, a, torque)
            }
        };
        out[..np].copy_from_slice(vel);
        out[np] = om_dot;
        for i in 0..nq {
            out[np + 1 + i] = sc.u[i] - alpha * self.g[i];
        }
        out[np + 1 + nq] = (rx + m * yy * alpha) / m;
        out[np + 2 + nq] = (ry - m * x * alpha) / m;
        out[np + 3 + nq] = rz / m;
        Diag { alpha, rope_force: tension, required_torque: req }
    }

    /// Rope force on the load for `d = p_load − p_tip` and its rate.
    #[inline]
    pub(super) fn rope_force(&self, d: [f64; 3], dd: [f64; 3]) -> [f64; 3] {
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let e = [d[0] / l, d[1] / l, d[2] / l];
        let ldot = e[0] * dd[0] + e[1] * dd[1] + e[2] * dd[2];
        let t = self.rope.tension(l, ldot);
        [-t * e[0], -t * e[1], -t * e[2]]
    }

    /// `∂F/∂d` and `∂F/∂ḋ` of the rope force (central differences of a closed-form function).
    #[inline]
    pub(super) fn rope_jacobian(&self, d: [f64; 3], dd: [f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let (mut jd, mut jv) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let hp = 1e-6 * l.max(1e-3);
        let hv = 1e-6;
        for j in 0..3 {
            let (mut a, mut b) = (d, d);
            a[j] += hp;
            b[j] -= hp;
            let (fa, fb) = (self.rope_force(a, dd), self.rope_force(b, dd));
            let (mut av, mut bv) = (dd, dd);
            av[j] += hv;
            bv[j] -= hv;
            let (ga, gb) = (self.rope_force(d, av), self.rope_force(d, bv));
            for i in 0..3 {
                jd[i][j] = (fa[i] - fb[i]) / (2.0 * hp);
                jv[i][j] = (ga[i] - gb[i]) / (2.0 * hv);
            }
        }
        (jd, jv)
    }

    /// Energy and angular momentum about the slewing axis.
    #[inline]
    pub fn invariants(&self, y: &[f64]) -> (f64, f64) {
        let StateView { q, x, yy, z, om, qd, xd, yd, zd, .. } = self.view(y);
        let m = self.mass;
        let b = &self.beam;
        let cqd: f64 = b.coupling.iter().zip(qd).map(|(a, c)| a * c).sum();
        let qmq = b.mass.quad(q, q);
        let kin = 0.5 * self.j_super * om * om + 0.5 * b.mass.quad(qd, qd) + om * cqd + 0.5 * om * om * (b.slew_inertia + qmq) + 0.5 * m * ((xd - om * yy).powi(2) + (yd + om * x).powi(2) + zd * zd);
        let tip = b.tip();
        let d = [x - self.tip_radius, yy - q[tip], z - self.tip_height];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let pot = 0.5 * b.stiffness.quad(q, q) + m * self.gravity * z + self.rope.energy(l);
        let h = (self.j_super + b.slew_inertia + qmq + m * (x * x + yy * yy)) * om + cqd + m * (x * yd - yy * xd);
        (kin + pot, h)
    }
}
