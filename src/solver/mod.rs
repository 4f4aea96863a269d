//! Integrators used inside the FMUs.
//!
//! Hydraulic chambers and stiff end stops make the equations stiff (eigenvalues of −3000 1/s
//! next to a 1–8 Hz mechanical mode), so an explicit method would need tiny steps or return
//! garbage. [`Rosenbrock23`] is the L-stable linearly implicit Rosenbrock pair of Shampine and
//! Reichelt (MATLAB's `ode23s`): one LU of `I − h·d·J` per step, order 2 with an order-3 error
//! estimate and adaptive step size. Its whole state is the state vector and the next step size,
//! so `fmi2GetFMUstate` saves it exactly and a restored instance continues bit for bit.
//! One implementation, generic over nalgebra's dimension: [`Rosenbrock23<N>`](Rosenbrock23)
//! (fixed-size vectors on the stack) and [`Rosenbrock23Dyn`] (state dimension chosen by a
//! parameter, e.g. the number of beam elements, workspace allocated once at construction); a
//! step allocates nothing in either.

pub mod rosenbrock;
pub use rosenbrock::{DenseStep, Rosenbrock, Rosenbrock23, Rosenbrock23Dyn, SolveError, Tolerances};

/// The model-supplied linear algebra of the structured path.
pub mod structured;
pub use structured::StructuredJacobian;

/// Band and bordered-band (arrow) solves for flexible-body models.
pub mod bordered_band;

/// The last evaluation of an expensive function of the state inside one integration call
/// (a local of `do_step`, never part of the FMU state): the Rosenbrock step takes its Jacobian
/// at the point of the preceding right-hand side and the step's end point is where the outputs
/// are written, so a hit returns the very same numbers without recomputing them.
pub struct LastEval<K: Copy + PartialEq + Default, V: Copy + Default> {
    valid: std::cell::Cell<bool>,
    // Always initialised (defaults until the first evaluation) rather than an `Option`: the
    // optimiser may compare the key before testing the flag, which must not read undefined
    // memory (valgrind memcheck runs over the FMUs).
    entry: std::cell::Cell<(K, V)>,
}

impl<K: Copy + PartialEq + Default, V: Copy + Default> LastEval<K, V> {
    pub fn new() -> Self {
        LastEval { valid: std::cell::Cell::new(false), entry: std::cell::Cell::new(Default::default()) }
    }
    /// The value at `key`: the stored one when `key` equals the last key bit for bit, else
    /// `compute()` (stored).
    #[inline]
    pub fn get_or(&self, key: K, compute: impl FnOnce() -> V) -> V {
        let (k, v) = self.entry.get();
        if self.valid.get() && k == key {
            return v;
        }
        let v = compute();
        self.entry.set((key, v));
        self.valid.set(true);
        v
    }
}

impl<K: Copy + PartialEq + Default, V: Copy + Default> Default for LastEval<K, V> {
    fn default() -> Self {
        Self::new()
    }
}

/// A failed integration over a communication step is an `fmi2Discard` at the last time the
/// integrator reached (the model's state is the one at that time).
impl From<Result<(), (SolveError, f64)>> for crate::fmi::model::StepOutcome {
    fn from(r: Result<(), (SolveError, f64)>) -> Self {
        match r {
            Ok(()) => Self::Ok,
            Err((e, t)) => Self::Discard { message: e.to_string(), last_successful_time: t },
        }
    }
}
