//! In-plane (luffing-plane) behaviour of the seed-002 lattice boom: a beam of Timoshenko
//! elements pinned at the boom foot and held at its tip by the suspension ties, "described as
//! one truss element" (seed 002, Section 6; tie area of Table 1), running from the boom tip to
//! the head of a mast on the superstructure. Section data: Table 1's values about the element
//! yy axis (I_yy = 0.0838 m⁴, A_s,yy = 0.0034 m²), the effective area 0.0443 m² for the axial
//! stiffness of the boom.
//!
//! Coordinates in the luffing plane (r horizontal outwards from the slewing axis, z up): boom
//! axis `ê = (cos β, sin β)`, in-plane normal `n̂ = (sin β, −cos β)` (forwards/down: the sense in
//! which gravity and the load bend the boom). DOFs `[θ_0, v_1, θ_1, …, v_n, θ_n, u]`: the foot
//! rotation (pin: v_0 = 0), transverse displacement and section rotation of nodes 1…n, and the
//! axial displacement u of the tip along ê (one bar element EA/L; the foot is fixed axially).
//! The tip moves by `d = v_n·n̂ + u·ê`; the tie (direction t̂ from the tip towards the mast
//! head, stiffness k_t = E·A_t/ℓ_t) stretches by `δ = −d·t̂`, tension `T = k_t·δ`. The tie is
//! stress-free in the unloaded (nominal) geometry; linear theory (no P-Δ terms).
//!
//! The band structure of the beam is kept: the tie couples v_n and u, two indices apart.

use super::timoshenko_beam::{lowest_frequency, BandCholesky, BandMatrix, BeamSection};

#[derive(Clone, Debug)]
pub struct TiedBoom {
    pub section: BeamSection,
    pub length: f64,
    pub elements: usize,
    /// Boom axis ê and in-plane normal n̂ as (r, z) components.
    pub axis: [f64; 2],
    pub normal: [f64; 2],
    /// Unit vector from the boom tip towards the mast head.
    pub tie_dir: [f64; 2],
    pub tie_length: f64,
    /// Axial tie stiffness E·A_t/ℓ_t [N/m].
    pub tie_stiffness: f64,
    /// Axial boom stiffness E·A/L [N/m].
    pub axial_stiffness: f64,
    pub stiffness: BandMatrix,
    pub mass: BandMatrix,
}

/// Static in-plane state of the tied boom.
#[derive(Clone, Debug)]
pub struct InPlaneState {
    /// Nodal solution `[θ_0, v_1, θ_1, …, v_n, θ_n, u]`.
    pub x: Vec<f64>,
    /// Tie tension [N].
    pub tie_force: f64,
    /// Tip displacement in (r, z) [m].
    pub tip_displacement: [f64; 2],
}

impl TiedBoom {
    /// `foot` and `mast_head` in (r, z) [m]; `cos_beta` of the (unloaded) boom angle.
    #[allow(clippy::too_many_arguments)]
    pub fn new(section: BeamSection, length: f64, elements: usize, cos_beta: f64, foot: [f64; 2], mast_head: [f64; 2], tie_area: f64, tie_modulus: f64, axial_area: f64) -> TiedBoom {
        let sin_b = (1.0 - cos_beta * cos_beta).sqrt();
        let axis = [cos_beta, sin_b];
        let normal = [sin_b, -cos_beta];
        let tip = [foot[0] + length * axis[0], foot[1] + length * axis[1]];
        let d = [mast_head[0] - tip[0], mast_head[1] - tip[1]];
        let tie_length = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let tie_dir = [d[0] / tie_length, d[1] / tie_length];
        let tie_stiffness = tie_modulus * tie_area / tie_length;
        let axial_stiffness = section.youngs_modulus * axial_area / length;
        let n = 2 * elements + 2;
        let le = length / elements as f64;
        let ke = section.stiffness(le);
        let me = section.mass(le);
        let mut stiffness = BandMatrix::zeros(n);
        let mut mass = BandMatrix::zeros(n);
        for e in 0..elements {
            let idx = |a: usize| global_dof(e, a);
            for a in 0..4 {
                for b in 0..4 {
                    if let (Some(i), Some(j)) = (idx(a), idx(b)) {
                        if i <= j {
                            stiffness.add_upper(i, j, ke[a][b]);
                            mass.add_upper(i, j, me[a][b]);
                        }
                    }
                }
            }
        }
        let (iv, iu) = (2 * elements - 1, 2 * elements + 1);
        let a = normal[0] * tie_dir[0] + normal[1] * tie_dir[1];
        let b = axis[0] * tie_dir[0] + axis[1] * tie_dir[1];
        stiffness.add_upper(iv, iv, tie_stiffness * a * a);
        stiffness.add_upper(iv, iu, tie_stiffness * a * b);
        stiffness.add_upper(iu, iu, tie_stiffness * b * b + axial_stiffness);
        // consistent axial mass of the bar at the free end (foot fixed): μL/3
        mass.add_upper(iu, iu, section.mass_per_length * length / 3.0);
        TiedBoom { section, length, elements, axis, normal, tie_dir, tie_length, tie_stiffness, axial_stiffness, stiffness, mass }
    }

    pub fn dofs(&self) -> usize {
        2 * self.elements + 2
    }
    /// Index of the tip's transverse displacement v_n.
    pub fn tip_transverse(&self) -> usize {
        2 * self.elements - 1
    }
    /// Index of the tip's axial displacement u.
    pub fn tip_axial(&self) -> usize {
        2 * self.elements + 1
    }
    /// `(n̂·t̂, ê·t̂)`.
    pub fn tie_projections(&self) -> (f64, f64) {
        let t = self.tie_dir;
        (self.normal[0] * t[0] + self.normal[1] * t[1], self.axis[0] * t[0] + self.axis[1] * t[1])
    }

    /// Consistent load vector of gravity `g` (downwards) on the boom plus a point force
    /// `f_tip = (F_r, F_z)` at the tip.
    pub fn load_vector(&self, gravity: f64, f_tip: [f64; 2]) -> Vec<f64> {
        let mu = self.section.mass_per_length;
        let le = self.length / self.elements as f64;
        // gravity per length along n̂ and ê: μ·(0, −g)·n̂, μ·(0, −g)·ê
        let p = -mu * gravity * self.normal[1];
        let pa = -mu * gravity * self.axis[1];
        let mut f = vec![0.0; self.dofs()];
        for e in 0..self.elements {
            let fe = [p * le / 2.0, p * le * le / 12.0, p * le / 2.0, -p * le * le / 12.0];
            let gi = |a: usize| global_dof(e, a);
            for (a, x) in fe.iter().enumerate() {
                if let Some(i) = gi(a) {
                    f[i] += x;
                }
            }
        }
        let (iv, iu) = (self.tip_transverse(), self.tip_axial());
        f[iu] += pa * self.length / 2.0 + f_tip[0] * self.axis[0] + f_tip[1] * self.axis[1];
        f[iv] += f_tip[0] * self.normal[0] + f_tip[1] * self.normal[1];
        f
    }

    /// Static deflection under gravity and the tip force (one banded Cholesky solve).
    pub fn static_state(&self, gravity: f64, f_tip: [f64; 2]) -> Result<InPlaneState, String> {
        let mut x = self.load_vector(gravity, f_tip);
        BandCholesky::new(&self.stiffness)?.solve(&mut x);
        let (v, u) = (x[self.tip_transverse()], x[self.tip_axial()]);
        let (a, b) = self.tie_projections();
        let tie_force = -self.tie_stiffness * (a * v + b * u);
        let tip_displacement = [v * self.normal[0] + u * self.axis[0], v * self.normal[1] + u * self.axis[1]];
        Ok(InPlaneState { x, tie_force, tip_displacement })
    }

    /// Nodal `[r_k, dr/ds_k]` of the deflected boom axis (`foot_r` = radius of the foot),
    /// for the slewing coupling of the lateral problem. Axial displacement linear along the boom.
    pub fn radius_profile(&self, foot_r: f64, st: &InPlaneState) -> Vec<[f64; 2]> {
        let le = self.length / self.elements as f64;
        let u = st.x[self.tip_axial()];
        (0..=self.elements)
            .map(|k| {
                let s = k as f64 * le;
                let (v, th) = if k == 0 { (0.0, st.x[0]) } else { (st.x[2 * k - 1], st.x[2 * k]) };
                let ua = u * s / self.length;
                [foot_r + (s + ua) * self.axis[0] + v * self.normal[0], (1.0 + u / self.length) * self.axis[0] + th * self.normal[0]]
            })
            .collect()
    }

    /// Lowest natural frequency [Hz] of the unloaded tied boom.
    pub fn first_frequency(&self) -> Result<f64, String> {
        lowest_frequency(&self.stiffness, &self.mass)
    }
}

/// Global index of local DOF `a` of element `e` (element DOFs [v_e, θ_e, v_e+1, θ_e+1]; the
/// foot deflection v_0 is pinned, so it has none).
fn global_dof(e: usize, a: usize) -> Option<usize> {
    match (e + a / 2, a % 2) {
        (0, 0) => None,
        (0, _) => Some(0),
        (k, 0) => Some(2 * k - 1),
        (k, _) => Some(2 * k),
    }
}
