//! Flexible luffing boom in a floating frame (seed 000, eqs. 5–6 and 17–18: large rigid
//! rotation plus elastic bending, the elastic field interpolated by finite elements).
//!
//! The body frame rotates with the boom angle θ about the foot A; its x axis is the tangent
//! of the boom axis at the foot (a "tangent frame": the elastic field is clamped at A). A point
//! at arc length s of the axis sits at `r = R(θ)·(s, w(s))` with the bending deflection
//! `w(s) = φ(s)·q`, interpolated by `n` uniform Euler–Bernoulli elements with cubic Hermite
//! shape functions (nodal DOFs w_i, w'_i; 2n elastic coordinates). Assumptions: uniform
//! mass per length μ and bending stiffness EI, axially rigid, bending in the luffing plane
//! only, small deflections. The kinetic energy is
//! `T = ½ ∫ μ (ẇ + θ̇ s)² ds = ½ [θ̇ q̇]ᵀ [[J0, cᵀ], [c, M_ee]] [θ̇ q̇]` (the centrifugal
//! term ½θ̇²∫μw² ds is of second order in the deflection and dropped), so the mass matrix is
//! constant. Gravity: `V_g = g(sin θ·S1 + cos θ·fᵀq)`, with `S1 = ∫μ s ds` and `f = ∫μ φ ds`.
//! With consistent (Hermite) loads the nodal displacements of this element are exact for
//! Euler–Bernoulli statics, and the bending frequencies converge from above as n grows.

use nalgebra::{DMatrix, DVector};

/// Uniform Euler–Bernoulli boom, clamped in its floating frame at s = 0.
#[derive(Clone, Debug)]
pub struct FlexibleBoom {
    /// Length L from the foot A to the tip [m].
    pub length: f64,
    /// Mass per length μ [kg/m].
    pub mass_per_length: f64,
    /// Bending stiffness EI [N·m²].
    pub bending_stiffness: f64,
    /// Number of elements n.
    pub elements: usize,
    /// Elastic mass matrix M_ee (2n × 2n).
    pub mass: DMatrix<f64>,
    /// Elastic stiffness matrix K (2n × 2n).
    pub stiffness: DMatrix<f64>,
    /// Rotation–elastic coupling c = ∫μ s φ ds.
    pub coupling: DVector<f64>,
    /// Gravity vector f = ∫μ φ ds.
    pub gravity_vector: DVector<f64>,
    /// J0 = ∫μ s² ds (rigid moment of inertia about A) [kg·m²].
    pub inertia_foot: f64,
    /// S1 = ∫μ s ds [kg·m].
    pub first_moment: f64,
}

/// Shape functions of the deflection at one arc length.
#[derive(Clone, Copy, Debug)]
pub struct ShapeAt {
    /// Elastic DOF index of each of the 4 element DOFs (None = clamped at the foot).
    pub dofs: [Option<usize>; 4],
    /// φ_k(s).
    pub phi: [f64; 4],
    /// dφ_k/ds.
    pub dphi: [f64; 4],
}

impl ShapeAt {
    /// Deflection w(s) and slope w'(s) for elastic coordinates `q` (slice of length 2n).
    pub fn eval(&self, q: &[f64]) -> (f64, f64) {
        let (mut w, mut dw) = (0.0, 0.0);
        for k in 0..4 {
            if let Some(i) = self.dofs[k] {
                w += self.phi[k] * q[i];
                dw += self.dphi[k] * q[i];
            }
        }
        (w, dw)
    }
}

const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Cubic Hermite shape functions on [0, 1] (element length `le`): values, d/ds, d²/ds².
fn hermite(xi: f64, le: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [1.0 - 3.0 * x2 + 2.0 * x3, le * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, le * (-x2 + x3)];
    let d = [(-6.0 * xi + 6.0 * x2) / le, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / le, -2.0 * xi + 3.0 * x2];
    let dd = [(-6.0 + 12.0 * xi) / (le * le), (-4.0 + 6.0 * xi) / le, (6.0 - 12.0 * xi) / (le * le), (-2.0 + 6.0 * xi) / le];
    (n, d, dd)
}

impl FlexibleBoom {
    pub fn new(length: f64, mass: f64, bending_stiffness: f64, elements: usize) -> Self {
        assert!(elements >= 1);
        let mu = mass / length;
        let n = 2 * elements;
        let le = length / elements as f64;
        let mut m = DMatrix::zeros(n, n);
        let mut k = DMatrix::zeros(n, n);
        let mut c = DVector::zeros(n);
        let mut f = DVector::zeros(n);
        for e in 0..elements {
            let dofs = Self::element_dofs(e);
            let s0 = e as f64 * le;
            for &(xi, wq) in &GAUSS4 {
                let (nn, _, dd) = hermite(xi, le);
                let s = s0 + xi * le;
                let w = wq * le;
                for a in 0..4 {
                    let Some(i) = dofs[a] else { continue };
                    f[i] += w * mu * nn[a];
                    c[i] += w * mu * s * nn[a];
                    for b in 0..4 {
                        let Some(j) = dofs[b] else { continue };
                        m[(i, j)] += w * mu * nn[a] * nn[b];
                        k[(i, j)] += w * bending_stiffness * dd[a] * dd[b];
                    }
                }
            }
        }
        FlexibleBoom {
            length,
            mass_per_length: mu,
            bending_stiffness,
            elements,
            mass: m,
            stiffness: k,
            coupling: c,
            gravity_vector: f,
            inertia_foot: mu * length.powi(3) / 3.0,
            first_moment: mu * length * length / 2.0,
        }
    }

    /// Number of elastic coordinates (2n).
    pub fn dofs(&self) -> usize {
        2 * self.elements
    }

    fn element_dofs(e: usize) -> [Option<usize>; 4] {
        let right = [Some(2 * e), Some(2 * e + 1)];
        if e == 0 {
            [None, None, right[0], right[1]]
        } else {
            [Some(2 * e - 2), Some(2 * e - 1), right[0], right[1]]
        }
    }

    /// Shape functions at arc length `s` ∈ [0, L].
    pub fn shape_at(&self, s: f64) -> ShapeAt {
        let le = self.length / self.elements as f64;
        let s = s.clamp(0.0, self.length);
        let e = ((s / le).floor() as usize).min(self.elements - 1);
        let xi = (s - e as f64 * le) / le;
        let (phi, dphi, _) = hermite(xi, le);
        ShapeAt { dofs: Self::element_dofs(e), phi, dphi }
    }

    /// Index of the tip deflection w(L) in q.
    pub fn tip_dof(&self) -> usize {
        2 * self.elements - 2
    }

    /// Boom mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.mass_per_length * self.length
    }

    /// Bending frequencies [Hz] of the boom clamped at the foot (θ held), ascending:
    /// `K v = ω² M_ee v` by Cholesky reduction to a symmetric eigenproblem.
    pub fn clamped_frequencies(&self) -> Vec<f64> {
        let l = self.mass.clone().cholesky().expect("mass matrix is positive definite").l();
        let li = l.clone().try_inverse().expect("invertible");
        let a = &li * &self.stiffness * li.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let mut w: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().map(|x| x.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
        w.sort_by(|a, b| a.partial_cmp(b).unwrap());
        w
    }

    /// Analytic bending frequencies [Hz] of a uniform clamped-free Euler–Bernoulli beam:
    /// `f_k = (β_k L)²/(2π)·sqrt(EI/(μL⁴))` with β₁L = 1.8751, β₂L = 4.6941.
    pub fn analytic_cantilever_frequency(&self, mode: usize) -> f64 {
        const BL: [f64; 4] = [1.875_104_068_711_961, 4.694_091_132_974_175, 7.854_757_438_237_613, 10.995_540_734_875_467];
        let b = BL[mode.min(3)];
        b * b / (2.0 * std::f64::consts::PI) * (self.bending_stiffness / (self.mass_per_length * self.length.powi(4))).sqrt()
    }
}
