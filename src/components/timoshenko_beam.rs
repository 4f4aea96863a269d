//! Lateral (out-of-plane) bending of the seed-002 lattice boom as a cantilever of Timoshenko
//! beam elements (seed 002, Section 3 and Section 6: "eight Timoshenko boom elements", Table 1
//! section data), in the floating frame of the rotating superstructure.
//!
//! Element DOFs `[w1, θ1, w2, θ2]` (lateral displacement and section rotation). Stiffness:
//! Przemieniecki's shear-deformable beam, `K = EI/((1+Φ)L³)·[12, 6L, −12, 6L; 6L, (4+Φ)L², −6L,
//! (2−Φ)L²; …]`, `Φ = 12EI/(G·A_s·L²)`. Mass: the consistent translational mass of the same
//! interpolation (reduces to the Euler–Bernoulli 156/22L/54/13L/4L²/3L² matrix for Φ = 0);
//! rotary inertia of the sections is neglected (lattice boom: mass sits in the chords, the
//! effect is below 0.1 % on the first modes). The foot node is clamped to the superstructure.
//!
//! The assembled matrices are banded (half-bandwidth 3) and stored as such; [`BandCholesky`]
//! factorises the mass matrix once so each right-hand side solves `M·a = r` in O(n).

/// Half-bandwidth of the assembled cantilever matrices (two DOFs per node).
pub const BAND: usize = 3;

#[derive(Clone, Copy, Debug)]
pub struct BeamSection {
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Shear modulus G [Pa].
    pub shear_modulus: f64,
    /// Second moment of area for the bending considered [m⁴].
    pub second_moment: f64,
    /// Reduced (effective) shear area A_s [m²].
    pub shear_area: f64,
    /// Mass per unit length [kg/m].
    pub mass_per_length: f64,
}

impl BeamSection {
    pub fn shear_factor(&self, le: f64) -> f64 {
        12.0 * self.youngs_modulus * self.second_moment / (self.shear_modulus * self.shear_area * le * le)
    }
    /// Element stiffness matrix (row-major 4×4).
    pub fn stiffness(&self, le: f64) -> [[f64; 4]; 4] {
        let phi = self.shear_factor(le);
        let c = self.youngs_modulus * self.second_moment / ((1.0 + phi) * le * le * le);
        let l = le;
        let k = [
            [12.0, 6.0 * l, -12.0, 6.0 * l],
            [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
            [-12.0, -6.0 * l, 12.0, -6.0 * l],
            [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
        ];
        k.map(|r| r.map(|x| x * c))
    }
    /// Consistent translational mass matrix (row-major 4×4).
    pub fn mass(&self, le: f64) -> [[f64; 4]; 4] {
        let p = self.shear_factor(le);
        let c = self.mass_per_length * le / ((1.0 + p) * (1.0 + p));
        let l = le;
        let m11 = 13.0 / 35.0 + 7.0 * p / 10.0 + p * p / 3.0;
        let m12 = (11.0 / 210.0 + 11.0 * p / 120.0 + p * p / 24.0) * l;
        let m13 = 9.0 / 70.0 + 3.0 * p / 10.0 + p * p / 6.0;
        let m14 = -(13.0 / 420.0 + 3.0 * p / 40.0 + p * p / 24.0) * l;
        let m22 = (1.0 / 105.0 + p / 60.0 + p * p / 120.0) * l * l;
        let m24 = -(1.0 / 140.0 + p / 60.0 + p * p / 120.0) * l * l;
        let m = [[m11, m12, m13, m14], [m12, m22, -m14, m24], [m13, -m14, m11, -m12], [m14, m24, -m12, m22]];
        m.map(|r| r.map(|x| x * c))
    }
}

/// Symmetric banded matrix: `band[i*(BAND+1) + k] = A[i][i+k]`.
#[derive(Clone, Debug)]
pub struct BandMatrix {
    pub n: usize,
    pub band: Vec<f64>,
}

impl BandMatrix {
    pub fn zeros(n: usize) -> Self {
        BandMatrix { n, band: vec![0.0; n * (BAND + 1)] }
    }
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (a, b) = if i <= j { (i, j) } else { (j, i) };
        if b - a > BAND {
            0.0
        } else {
            self.band[a * (BAND + 1) + (b - a)]
        }
    }
    #[inline]
    pub fn add_upper(&mut self, i: usize, j: usize, x: f64) {
        debug_assert!(i <= j && j - i <= BAND);
        self.band[i * (BAND + 1) + (j - i)] += x;
    }
    /// Row i of `A·x` (interior rows on fixed-size windows, one index check per row; the
    /// summation order is the same on both paths).
    #[inline(always)]
    fn row(&self, x: &[f64], i: usize) -> f64 {
        let n = self.n;
        const W: usize = BAND + 1;
        if i >= BAND && i + BAND < n {
            let b: &[f64; 4 * W] = self.band[(i - BAND) * W..(i + 1) * W].try_into().unwrap();
            let xw: &[f64; 2 * BAND + 1] = x[i - BAND..=i + BAND].try_into().unwrap();
            let mut s = b[BAND * W] * xw[BAND];
            for k in 1..=BAND {
                s += b[BAND * W + k] * xw[BAND + k];
                s += b[(BAND - k) * W + k] * xw[BAND - k];
            }
            return s;
        }
        let mut s = self.band[i * W] * x[i];
        for k in 1..=BAND {
            if i + k < n {
                s += self.band[i * W + k] * x[i + k];
            }
            if i >= k {
                s += self.band[(i - k) * W + k] * x[i - k];
            }
        }
        s
    }
    /// `y = A·x` (y overwritten).
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y[..self.n].iter_mut().enumerate() {
            *yi = self.row(x, i);
        }
    }
    /// `y1 = A·x1`, `y2 = A·x2` in one pass (each exactly as [`BandMatrix::mul_into`]).
    pub fn mul_into2(&self, x1: &[f64], y1: &mut [f64], x2: &[f64], y2: &mut [f64]) {
        for (i, (a, b)) in y1[..self.n].iter_mut().zip(&mut y2[..self.n]).enumerate() {
            *a = self.row(x1, i);
            *b = self.row(x2, i);
        }
    }
    /// `ya = A·x`, `yb = B·x` in one pass (same size; each exactly as `mul_into`).
    pub fn mul_pair_into(a: &BandMatrix, b: &BandMatrix, x: &[f64], ya: &mut [f64], yb: &mut [f64]) {
        assert_eq!(a.n, b.n, "band sizes");
        for (i, (p, q)) in ya[..a.n].iter_mut().zip(&mut yb[..a.n]).enumerate() {
            *p = a.row(x, i);
            *q = b.row(x, i);
        }
    }
    /// `xᵀ·A·y`.
    pub fn quad(&self, x: &[f64], y: &[f64]) -> f64 {
        let n = self.n;
        const W: usize = BAND + 1;
        let mut s = 0.0;
        for i in 0..n {
            if i + BAND < n {
                let b: &[f64; W] = self.band[i * W..(i + 1) * W].try_into().unwrap();
                let xw: &[f64; W] = x[i..i + W].try_into().unwrap();
                let yw: &[f64; W] = y[i..i + W].try_into().unwrap();
                s += xw[0] * b[0] * yw[0];
                for k in 1..=BAND {
                    s += b[k] * (xw[0] * yw[k] + xw[k] * yw[0]);
                }
                continue;
            }
            s += x[i] * self.band[i * W] * y[i];
            for k in 1..=BAND {
                if i + k < n {
                    let a = self.band[i * W + k];
                    s += a * (x[i] * y[i + k] + x[i + k] * y[i]);
                }
            }
        }
        s
    }
    /// `(x1ᵀ·A·y1, x2ᵀ·A·y2)` in one pass (each exactly as [`BandMatrix::quad`]).
    pub fn quad2(&self, x1: &[f64], y1: &[f64], x2: &[f64], y2: &[f64]) -> (f64, f64) {
        let n = self.n;
        const W: usize = BAND + 1;
        let (mut s, mut t) = (0.0, 0.0);
        for i in 0..n {
            if i + BAND < n {
                let b: &[f64; W] = self.band[i * W..(i + 1) * W].try_into().unwrap();
                let (xw, yw): (&[f64; W], &[f64; W]) = (x1[i..i + W].try_into().unwrap(), y1[i..i + W].try_into().unwrap());
                let (uw, vw): (&[f64; W], &[f64; W]) = (x2[i..i + W].try_into().unwrap(), y2[i..i + W].try_into().unwrap());
                s += xw[0] * b[0] * yw[0];
                t += uw[0] * b[0] * vw[0];
                for k in 1..=BAND {
                    s += b[k] * (xw[0] * yw[k] + xw[k] * yw[0]);
                    t += b[k] * (uw[0] * vw[k] + uw[k] * vw[0]);
                }
                continue;
            }
            s += x1[i] * self.band[i * W] * y1[i];
            t += x2[i] * self.band[i * W] * y2[i];
            for k in 1..=BAND {
                if i + k < n {
                    let a = self.band[i * W + k];
                    s += a * (x1[i] * y1[i + k] + x1[i + k] * y1[i]);
                    t += a * (x2[i] * y2[i + k] + x2[i + k] * y2[i]);
                }
            }
        }
        (s, t)
    }
}

/// Banded Cholesky factor `A = L·Lᵀ` (L stored by rows in band form below the diagonal).
#[derive(Clone, Debug)]
pub struct BandCholesky {
    n: usize,
    /// `l[i*(BAND+1) + k] = L[i][i-k]`.
    l: Vec<f64>,
}

impl BandCholesky {
    pub fn new(a: &BandMatrix) -> Result<Self, String> {
        let mut c = BandCholesky { n: a.n, l: vec![0.0; a.n * (BAND + 1)] };
        c.refactor(a)?;
        Ok(c)
    }
    /// Factorise `a` (same size as the factor) into the existing storage: no allocation, so
    /// an integrator can refactor an iteration matrix every step.
    pub fn refactor(&mut self, a: &BandMatrix) -> Result<(), String> {
        let n = a.n;
        assert_eq!(n, self.n, "band factor size");
        let l = &mut self.l;
        const W: usize = BAND + 1;
        for i in 0..n {
            for k in (0..=BAND.min(i)).rev() {
                let j = i - k; // L[i][j]
                let mut s = a.band[j * W + k];
                // sum over p = j − m < j of L[i][p] L[j][p], inside the band (k + m ≤ BAND)
                for m in 1..=(BAND - k).min(j) {
                    s -= l[i * W + k + m] * l[j * W + m];
                }
                if k == 0 {
                    if !(s > 0.0) {
                        return Err("beam matrix is not positive definite".into());
                    }
                    l[i * W] = s.sqrt();
                } else {
                    l[i * W + k] = s / l[j * W];
                }
            }
        }
        Ok(())
    }
    /// Solve `A·x = b` in place.
    pub fn solve(&self, x: &mut [f64]) {
        let n = self.n;
        const W: usize = BAND + 1;
        let x = &mut x[..n];
        let l = &self.l[..n * W];
        for i in 0..n {
            let li: &[f64; W] = l[i * W..(i + 1) * W].try_into().unwrap();
            let mut s = x[i];
            if i >= BAND {
                let xw: &[f64; BAND] = x[i - BAND..i].try_into().unwrap();
                for k in 1..=BAND {
                    s -= li[k] * xw[BAND - k];
                }
            } else {
                for k in 1..=i {
                    s -= li[k] * x[i - k];
                }
            }
            x[i] = s / li[0];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            if i + BAND < n {
                // L[i+k][i] at l[(i+k)·W + k], k = 1..=BAND: entries i·W + k·(W+1)
                let lw: &[f64; 4 * W] = l[i * W..(i + BAND + 1) * W].try_into().unwrap();
                let xw: &[f64; W] = x[i..i + W].try_into().unwrap();
                for k in 1..=BAND {
                    s -= lw[k * (W + 1)] * xw[k];
                }
            } else {
                for k in 1..=BAND {
                    if i + k < n {
                        s -= l[(i + k) * W + k] * x[i + k];
                    }
                }
            }
            x[i] = s / l[i * W];
        }
    }
}

/// The boom as a clamped cantilever of `elements` equal Timoshenko elements, lying along a line
/// whose horizontal distance from the slewing axis is `r(s) = foot_radius + s·cos β`.
#[derive(Clone, Debug)]
pub struct Cantilever {
    pub section: BeamSection,
    pub length: f64,
    pub elements: usize,
    /// Free DOFs: `[w_1, θ_1, …, w_n, θ_n]` (node 0 at the foot is clamped).
    pub stiffness: BandMatrix,
    pub mass: BandMatrix,
    /// `∫ μ·r(s)·N(s) ds` on the free DOFs: inertial coupling to the slewing angle.
    pub coupling: Vec<f64>,
    /// Nodal values of a rigid slew rotation, `w_k = r(s_k)`, `θ_k = cos β` (free DOFs).
    pub rigid_mode: Vec<f64>,
    /// `∫ μ·r² ds`: the boom's moment of inertia about the slewing axis.
    pub slew_inertia: f64,
}

impl Cantilever {
    pub fn new(section: BeamSection, length: f64, elements: usize, foot_radius: f64, cos_beta: f64) -> Cantilever {
        let le = length / elements as f64;
        let profile: Vec<[f64; 2]> = (0..=elements).map(|k| [foot_radius + k as f64 * le * cos_beta, cos_beta]).collect();
        Self::with_radius_profile(section, length, elements, &profile)
    }

    /// As [`Cantilever::new`], with the distance from the slewing axis given per node as
    /// `[r_k, dr/ds_k]` (`elements + 1` nodes, foot first): the boom axis in its statically
    /// deflected in-plane shape (Hermite interpolation of r between the nodes).
    pub fn with_radius_profile(section: BeamSection, length: f64, elements: usize, profile: &[[f64; 2]]) -> Cantilever {
        assert_eq!(profile.len(), elements + 1, "one [r, dr/ds] per node");
        let n = 2 * elements;
        let le = length / elements as f64;
        let ke = section.stiffness(le);
        let me = section.mass(le);
        let mut stiffness = BandMatrix::zeros(n);
        let mut mass = BandMatrix::zeros(n);
        let mut coupling = vec![0.0; n];
        let mut slew_inertia = 0.0;
        let rigid = |node: usize| profile[node];
        for e in 0..elements {
            // global indices of the element DOFs (None = clamped)
            let idx = |a: usize| -> Option<usize> {
                let node = e + a / 2;
                if node == 0 {
                    None
                } else {
                    Some(2 * (node - 1) + a % 2)
                }
            };
            let qr = [rigid(e)[0], rigid(e)[1], rigid(e + 1)[0], rigid(e + 1)[1]];
            for a in 0..4 {
                let mq: f64 = (0..4).map(|b| me[a][b] * qr[b]).sum();
                slew_inertia += qr[a] * mq;
                if let Some(i) = idx(a) {
                    coupling[i] += mq;
                    for b in 0..4 {
                        if let Some(j) = idx(b) {
                            if i <= j {
                                stiffness.add_upper(i, j, ke[a][b]);
                                mass.add_upper(i, j, me[a][b]);
                            }
                        }
                    }
                }
            }
        }
        let rigid_mode = (1..=elements).flat_map(|k| rigid(k)).collect();
        Cantilever { section, length, elements, stiffness, mass, coupling, rigid_mode, slew_inertia }
    }
    /// Add the geometric (P-Δ) stiffness of the axial forces, `compression[e]` per element
    /// (positive = compression, softening), with the consistent Euler–Bernoulli matrix
    /// `N/(30 L)·[36, 3L, −36, 3L; 3L, 4L², −3L, −L²; …]`, and a lateral spring `tip_spring` at
    /// the tip (e.g. the string stiffness T/ℓ of a tensioned tie).
    pub fn add_geometric_stiffness(&mut self, compression: &[f64], tip_spring: f64) {
        assert_eq!(compression.len(), self.elements);
        let l = self.length / self.elements as f64;
        let kg = [[36.0, 3.0 * l, -36.0, 3.0 * l], [3.0 * l, 4.0 * l * l, -3.0 * l, -l * l], [-36.0, -3.0 * l, 36.0, -3.0 * l], [3.0 * l, -l * l, -3.0 * l, 4.0 * l * l]];
        for (e, n) in compression.iter().enumerate() {
            let c = -n / (30.0 * l);
            for a in 0..4 {
                for b in 0..4 {
                    let (na, nb) = (e + a / 2, e + b / 2);
                    if na == 0 || nb == 0 {
                        continue;
                    }
                    let (i, j) = (2 * (na - 1) + a % 2, 2 * (nb - 1) + b % 2);
                    if i <= j {
                        self.stiffness.add_upper(i, j, c * kg[a][b]);
                    }
                }
            }
        }
        let t = self.tip();
        self.stiffness.add_upper(t, t, tip_spring);
    }

    pub fn dofs(&self) -> usize {
        2 * self.elements
    }
    /// Index of the tip's lateral displacement.
    pub fn tip(&self) -> usize {
        2 * self.elements - 2
    }
    /// Static tip deflection of the continuous Timoshenko cantilever under a tip force (hand
    /// formula `F·L³/(3EI) + F·L/(G·A_s)`).
    pub fn analytic_tip_flexibility(&self) -> f64 {
        let s = &self.section;
        self.length.powi(3) / (3.0 * s.youngs_modulus * s.second_moment) + self.length / (s.shear_modulus * s.shear_area)
    }
}

/// Lowest natural frequency [Hz] of `K x = ω² M x` (K, M banded, K positive definite), by
/// inverse iteration with the Rayleigh quotient.
pub fn lowest_frequency(k: &BandMatrix, m: &BandMatrix) -> Result<f64, String> {
    let n = k.n;
    let ch = BandCholesky::new(k)?;
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
    let mut y = vec![0.0; n];
    let mut lam = 0.0;
    for _ in 0..1000 {
        m.mul_into(&x, &mut y);
        ch.solve(&mut y);
        let nrm = y.iter().map(|a| a * a).sum::<f64>().sqrt();
        for i in 0..n {
            x[i] = y[i] / nrm;
        }
        let l = k.quad(&x, &x) / m.quad(&x, &x);
        let done = (l - lam).abs() < 1e-14 * l;
        lam = l;
        if done {
            break;
        }
    }
    Ok(lam.sqrt() / (2.0 * std::f64::consts::PI))
}
