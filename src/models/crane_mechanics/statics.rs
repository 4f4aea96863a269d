//! Initial state of the seed-000 crane: the static equilibrium at the initial boom angle and
//! the cylinder force that holds it (`cylinder.initial_force`, for the drive FMU's start).

use super::{rot, CraneMechanics};
use crate::portable_math::PortableMath;
use nalgebra::{DVector, Vector2};

impl CraneMechanics {
    /// Static equilibrium at θ0: elastic deflection, rope stretch, payload position and the
    /// holding cylinder force (fixed-point iteration; the geometric coupling of the deflection
    /// into the cylinder and rope terms is weak). With an initial swing angle φ0 the payload is
    /// released at rest: the rope then carries m·g·cos φ0 along its direction, and the boom is
    /// put in equilibrium under that force (so no bending mode is excited at the start).
    pub(super) fn solve_static(&mut self) -> Result<(), String> {
        let (nb, ng, nq) = (self.nb, self.ng, self.nb - 1);
        let tension = self.payload_mass * self.gravity * self.swing0.libm_cos();
        let lr = self.rope.static_length(tension);
        let (sw, cw) = self.swing0.libm_sin_cos();
        let k_lu = self.boom.stiffness.clone().lu();
        let mut y = DVector::zeros(2 * ng);
        y[0] = self.theta0;
        let mut w = self.work.clone();
        let mut force = 0.0;
        let mut converged = false;
        for _ in 0..100 {
            let it = self.boom.tip_dof();
            let (s, c) = self.theta0.libm_sin_cos();
            let tip = rot(s, c, Vector2::new(self.boom.length, y[1 + it]));
            y[nb] = tip.x + lr * sw;
            y[nb + 1] = tip.y - lr * cw;
            // Forces with F = 0, then F from the moment balance about A.
            let (ev0, _) = self.forces(&y, 0.0, &mut w);
            let f_new = -w.qb[0] / ev0.lever_arm;
            // Elastic: K q = Q_ext(q) + F ∂l/∂q  (w.qb holds Q_ext − K q for F = 0).
            let (_, _) = self.forces(&y, f_new, &mut w);
            let mut rhs = DVector::zeros(nq);
            for i in 0..nq {
                rhs[i] = w.qb[1 + i] + w.kq[i];
            }
            let q_new = k_lu.solve(&rhs).ok_or("boom stiffness matrix is singular")?;
            let dq = (&q_new - y.rows(1, nq)).amax();
            y.rows_mut(1, nq).copy_from(&q_new);
            let df = (f_new - force).abs();
            force = f_new;
            if dq < 1e-14 * (1.0 + q_new.amax()) && df < 1e-12 * force.abs().max(1.0) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err("static equilibrium of boom and payload did not converge".into());
        }
        let x = self.evaluate(&y, force).length - self.l_min;
        if x < 0.0 || x > self.stroke {
            return Err(format!("boom.initial_angle = {} rad puts the cylinder outside its stroke (position {:.3} m, stroke {} m)", self.theta0, x, self.stroke));
        }
        self.y = y;
        self.initial_force = force;
        Ok(())
    }
}
