//! Structured path of the Rosenbrock integrator ([`super::Rosenbrock::integrate_structured`]):
//! the model supplies `W = I − h·d·J` as a factorisation it builds itself (analytic or partly
//! differenced Jacobian, banded or bordered solve), instead of the dense column-by-column
//! difference Jacobian and dense LU of [`super::Rosenbrock23Dyn::integrate`]. Same step loop,
//! same step-size control, same saved state.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, Dyn, OVector};

/// The model's linear algebra for the Rosenbrock stages, over the state storage `D`
/// (run-time size unless given).
pub trait StructuredJacobian<D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D>,
{
    /// Build and factorise `W = I − hd·∂f/∂y` at `(t, y)` (`f0 = f(t, y)`); false if singular.
    fn factor(&mut self, t: f64, y: &OVector<f64, D>, f0: &OVector<f64, D>, hd: f64) -> bool;
    /// `x ← W⁻¹ x` with the last factorisation (a model that needs `hd` here keeps it from
    /// `factor`).
    fn solve(&mut self, x: &mut OVector<f64, D>);
    /// True if f does not depend on t explicitly (then ∂f/∂t = 0 and is not differenced).
    fn autonomous(&self) -> bool {
        false
    }
    /// Right-hand-side evaluations spent inside `factor` (for the statistics).
    fn rhs_evaluations(&self) -> u64 {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::Rosenbrock23Dyn;
    use nalgebra::{DMatrix, DVector};

    /// Dense exact Jacobian of a linear system, as a structured solver: same steps as the
    /// difference-Jacobian path.
    struct Dense {
        a: DMatrix<f64>,
        lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    }
    impl StructuredJacobian for Dense {
        fn factor(&mut self, _t: f64, _y: &DVector<f64>, _f0: &DVector<f64>, hd: f64) -> bool {
            let n = self.a.nrows();
            self.lu = Some((DMatrix::identity(n, n) - &self.a * hd).lu());
            true
        }
        fn solve(&mut self, x: &mut DVector<f64>) {
            let s = self.lu.as_ref().unwrap().solve(x).unwrap();
            x.copy_from(&s);
        }
        fn autonomous(&self) -> bool {
            true
        }
    }

    #[test]
    fn structured_path_matches_the_difference_jacobian_path() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -1e4, -0.5, 2e3, 0.0, 0.0, -50.0]);
        let y0 = DVector::from_vec(vec![0.1, 0.0, 1.0]);
        let mut f = |_t: f64, y: &DVector<f64>, o: &mut DVector<f64>| o.copy_from(&(&a * y));
        let mut s1 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let mut s2 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let (mut y1, mut y2) = (y0.clone(), y0.clone());
        s1.integrate(&mut f, 0.0, 1.0, &mut y1).unwrap();
        let mut j = Dense { a: a.clone(), lu: None };
        s2.integrate_structured(&mut f, &mut j, 0.0, 1.0, &mut y2).unwrap();
        assert!((&y1 - &y2).amax() < 1e-8, "{} vs {}", y1, y2);
        assert!(s1.n_steps.abs_diff(s2.n_steps) <= 2, "{} vs {} steps", s1.n_steps, s2.n_steps);
        assert!(s2.n_rhs < s1.n_rhs / 2, "no difference Jacobian: {} vs {}", s2.n_rhs, s1.n_rhs);
    }
}
