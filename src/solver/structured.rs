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
