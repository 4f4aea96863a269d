//! Banded and bordered-banded ("arrow") linear algebra without heap allocation after
//! construction, for flexible-body models: the beam's elastic coordinates give a banded block,
//! the few rigid-body / payload coordinates that couple to every node give a dense border.
//!
//! [`Band`]: square band matrix, LU without pivoting (the matrices here are mass/stiffness
//! combinations `M + a·K`, symmetric positive definite up to small local perturbations, so
//! pivoting is not needed; a vanishing pivot is reported, never divided by).
//! [`BorderedBand`]: `[[B, E], [F, C]]` with B banded (size n), border size m; factorised
//! through the Schur complement `C − F B⁻¹ E` (m × m, partial pivoting). Cost O(n·(kb² + m²)).
//! Index convention of `BorderedBand`: 0..n interior, n..n+m border.

/// Square band matrix of size n with half bandwidth kb (row-major band storage).
#[derive(Clone, Debug)]
pub struct Band {
    pub n: usize,
    pub kb: usize,
    a: Vec<f64>,
}

impl Band {
    pub fn zeros(n: usize, kb: usize) -> Self {
        Band { n, kb, a: vec![0.0; n * (2 * kb + 1)] }
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (2 * self.kb + 1) + (j + self.kb - i)
    }
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i.abs_diff(j) <= self.kb
    }
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.a[self.idx(i, j)]
        } else {
            0.0
        }
    }
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.a[k] = v;
    }
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.a[k] += v;
    }
    /// Band part of a dense matrix (entries outside the band must be zero; checked).
    pub fn from_dense(m: &nalgebra::DMatrix<f64>, kb: usize) -> Self {
        let n = m.nrows();
        let mut b = Band::zeros(n, kb);
        for i in 0..n {
            for j in 0..n {
                if b.in_band(i, j) {
                    b.set(i, j, m[(i, j)]);
                } else {
                    assert!(m[(i, j)] == 0.0, "entry ({}, {}) outside the band", i, j);
                }
            }
        }
        b
    }
    /// self = x·a + y·b (same shape).
    pub fn assign_combination(&mut self, x: f64, a: &Band, y: f64, b: &Band) {
        for ((s, p), q) in self.a.iter_mut().zip(&a.a).zip(&b.a) {
            *s = x * p + y * q;
        }
    }
    /// out[i] (+)= alpha · (A x)[i] for a slice x.
    #[inline]
    pub fn mul_add(&self, alpha: f64, x: &[f64], out: &mut [f64]) {
        match self.kb {
            3 => self.mul_add2_k::<3, 7, false>(alpha, x, 0.0, x, out),
            _ => self.mul_add2_k::<0, 1, false>(alpha, x, 0.0, x, out),
        }
    }
    /// out[i] += alpha1 · (A x1)[i], then out[i] += alpha2 · (A x2)[i], in one pass (the same
    /// arithmetic as two [`Band::mul_add`] calls).
    pub fn mul_add2(&self, alpha1: f64, x1: &[f64], alpha2: f64, x2: &[f64], out: &mut [f64]) {
        match self.kb {
            3 => self.mul_add2_k::<3, 7, true>(alpha1, x1, alpha2, x2, out),
            _ => self.mul_add2_k::<0, 1, true>(alpha1, x1, alpha2, x2, out),
        }
    }
    /// out[i] += alpha · (A x)[i], then out[i] += beta · (B y)[i], in one pass (A, B of the
    /// same shape; the same arithmetic as two [`Band::mul_add`] calls).
    pub fn mul_add_pair(a: &Band, alpha: f64, x: &[f64], b: &Band, beta: f64, y: &[f64], out: &mut [f64]) {
        assert!(a.n == b.n && a.kb == b.kb, "band shapes");
        let n = a.n;
        match a.kb {
            3 => {
                for (i, o) in out[..n].iter_mut().enumerate() {
                    *o += alpha * a.row::<3, 7>(x, i);
                    *o += beta * b.row::<3, 7>(y, i);
                }
            }
            _ => {
                for (i, o) in out[..n].iter_mut().enumerate() {
                    *o += alpha * a.row::<0, 1>(x, i);
                    *o += beta * b.row::<0, 1>(y, i);
                }
            }
        }
    }
    /// Row i of `A x` (j ascending). Rows that hold a whole band are done on fixed-size
    /// windows when `KB == kb` (`W = 2·KB + 1`); `KB = 0` is the plain loop for any kb. The
    /// summation order is the same on both paths, so the result does not depend on the path.
    #[inline(always)]
    fn row<const KB: usize, const W: usize>(&self, x: &[f64], i: usize) -> f64 {
        let (n, kb) = (self.n, self.kb);
        if KB > 0 {
            let row: &[f64; W] = self.a[i * W..(i + 1) * W].try_into().unwrap();
            let mut s = 0.0;
            if i >= KB && i + KB < n {
                let xw: &[f64; W] = x[i - KB..=i + KB].try_into().unwrap();
                for k in 0..W {
                    s += row[k] * xw[k];
                }
            } else {
                // first and last rows: the stored entries of columns 0 ≤ j < n only
                for k in KB.saturating_sub(i)..(n + KB - i).min(W) {
                    s += row[k] * x[i + k - KB];
                }
            }
            return s;
        }
        let w = 2 * kb + 1;
        let j0 = i.saturating_sub(kb);
        let j1 = (i + kb).min(n - 1);
        let mut s = 0.0;
        for j in j0..=j1 {
            s += self.a[i * w + (j + kb - i)] * x[j];
        }
        s
    }
    fn mul_add2_k<const KB: usize, const W: usize, const TWO: bool>(&self, alpha1: f64, x1: &[f64], alpha2: f64, x2: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (i, o) in out[..n].iter_mut().enumerate() {
            *o += alpha1 * self.row::<KB, W>(x1, i);
            if TWO {
                *o += alpha2 * self.row::<KB, W>(x2, i);
            }
        }
    }
    /// `xᵀ A x` (row by row, j ascending).
    pub fn quad(&self, x: &[f64]) -> f64 {
        let (n, kb) = (self.n, self.kb);
        let w = 2 * kb + 1;
        let x = &x[..n];
        let mut s = 0.0;
        for i in 0..n {
            let j0 = i.saturating_sub(kb);
            let j1 = (i + kb).min(n - 1);
            let row = &self.a[i * w + (j0 + kb - i)..i * w + (j1 + kb - i) + 1];
            for (a, xj) in row.iter().zip(&x[j0..=j1]) {
                s += x[i] * a * xj;
            }
        }
        s
    }
    /// In-place LU without pivoting. False if a pivot vanishes or is not finite.
    pub fn factor(&mut self) -> bool {
        match self.kb {
            3 => self.factor_k::<3>(),
            _ => self.factor_k::<0>(),
        }
    }
    fn factor_k<const KB: usize>(&mut self) -> bool {
        let (n, kb) = (self.n, self.kb);
        let w = 2 * kb + 1;
        let scale = self.a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for k in 0..n {
            let p = self.a[k * w + kb];
            if !(p.abs() > 1e-14 * scale) || !p.is_finite() {
                return false;
            }
            let i1 = (k + kb).min(n - 1);
            let (head, tail) = self.a.split_at_mut((k + 1) * w);
            if KB > 0 && k + KB < n {
                // full band below the pivot: rows k+1..=k+KB, columns k+1..=k+KB
                let rk: &[f64; KB] = head[k * w + KB + 1..k * w + 2 * KB + 1].try_into().unwrap();
                for i in 1..=KB {
                    let ri = &mut tail[(i - 1) * w..i * w];
                    let ik = KB - i;
                    let l = ri[ik] / p;
                    ri[ik] = l;
                    if l != 0.0 {
                        let rw: &mut [f64; KB] = (&mut ri[ik + 1..ik + 1 + KB]).try_into().unwrap();
                        for j in 0..KB {
                            rw[j] -= l * rk[j];
                        }
                    }
                }
                continue;
            }
            for i in k + 1..=i1 {
                let ri = &mut tail[(i - k - 1) * w..(i - k) * w];
                let ik = k + kb - i;
                let l = ri[ik] / p;
                ri[ik] = l;
                if l != 0.0 {
                    for j in k + 1..=i1 {
                        ri[j + kb - i] -= l * head[k * w + kb + (j - k)];
                    }
                }
            }
        }
        true
    }
    /// x ← A⁻¹ x with the factor of [`Band::factor`].
    pub fn solve(&self, x: &mut [f64]) {
        match self.kb {
            3 => self.solve_k::<3>(x),
            _ => self.solve_k::<0>(x),
        }
    }
    fn solve_k<const KB: usize>(&self, x: &mut [f64]) {
        let (n, kb) = (self.n, self.kb);
        let w = 2 * kb + 1;
        let x = &mut x[..n];
        for i in 0..n {
            let mut s = x[i];
            if KB > 0 && i >= KB {
                let row: &[f64; KB] = self.a[i * w..i * w + KB].try_into().unwrap();
                let xw: &[f64; KB] = x[i - KB..i].try_into().unwrap();
                for k in 0..KB {
                    s -= row[k] * xw[k];
                }
            } else {
                for j in i.saturating_sub(kb)..i {
                    s -= self.a[i * w + (j + kb - i)] * x[j];
                }
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            if KB > 0 && i + KB < n {
                let row: &[f64; KB] = self.a[i * w + KB + 1..i * w + 2 * KB + 1].try_into().unwrap();
                let xw: &[f64; KB] = x[i + 1..=i + KB].try_into().unwrap();
                for k in 0..KB {
                    s -= row[k] * xw[k];
                }
            } else {
                for j in i + 1..=(i + kb).min(n - 1) {
                    s -= self.a[i * w + (j + kb - i)] * x[j];
                }
            }
            x[i] = s / self.a[i * w + kb];
        }
    }
}

/// `[[B, E], [F, C]]`: band B (n × n), E = `col` (n × m), F = `row` (m × n), C = `corner`.
#[derive(Clone, Debug)]
pub struct BorderedBand {
    pub band: Band,
    pub m: usize,
    /// E[i][k] at col[k·n + i].
    pub col: Vec<f64>,
    /// F[k][j] at row[k·n + j].
    pub row: Vec<f64>,
    /// C[k][l] at corner[k·m + l].
    pub corner: Vec<f64>,
    z: Vec<f64>,
    schur: Vec<f64>,
    piv: Vec<usize>,
}

impl BorderedBand {
    pub fn zeros(n: usize, kb: usize, m: usize) -> Self {
        BorderedBand { band: Band::zeros(n, kb), m, col: vec![0.0; n * m], row: vec![0.0; n * m], corner: vec![0.0; m * m], z: vec![0.0; n * m], schur: vec![0.0; m * m], piv: vec![0; m] }
    }
    pub fn size(&self) -> usize {
        self.band.n + self.m
    }
    /// A[r][c] += v (r, c in 0..n+m). Entries of the interior outside the band must be zero:
    /// they are ignored (the caller's structure guarantees it).
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        let n = self.band.n;
        match (r < n, c < n) {
            (true, true) => {
                if self.band.in_band(r, c) {
                    self.band.add(r, c, v)
                } else {
                    debug_assert!(v.abs() < 1e-300, "({}, {}) outside the band: {}", r, c, v)
                }
            }
            (true, false) => self.col[(c - n) * n + r] += v,
            (false, true) => self.row[(r - n) * n + c] += v,
            (false, false) => self.corner[(r - n) * self.m + (c - n)] += v,
        }
    }
    /// Factorise in place (band LU, then the m × m Schur complement with partial pivoting).
    pub fn factor(&mut self) -> bool {
        let (n, m) = (self.band.n, self.m);
        if !self.band.factor() {
            return false;
        }
        self.z.copy_from_slice(&self.col);
        for k in 0..m {
            self.band.solve(&mut self.z[k * n..(k + 1) * n]);
        }
        for k in 0..m {
            for l in 0..m {
                let fz: f64 = self.row[k * n..(k + 1) * n].iter().zip(&self.z[l * n..(l + 1) * n]).map(|(a, b)| a * b).sum();
                self.schur[k * m + l] = self.corner[k * m + l] - fz;
            }
        }
        // dense LU with partial pivoting of the Schur complement
        let s = &mut self.schur;
        for k in 0..m {
            let mut p = k;
            for i in k + 1..m {
                if s[i * m + k].abs() > s[p * m + k].abs() {
                    p = i;
                }
            }
            self.piv[k] = p;
            if !(s[p * m + k].abs() > 0.0) || !s[p * m + k].is_finite() {
                return false;
            }
            if p != k {
                for j in 0..m {
                    s.swap(k * m + j, p * m + j);
                }
            }
            for i in k + 1..m {
                let l = s[i * m + k] / s[k * m + k];
                s[i * m + k] = l;
                for j in k + 1..m {
                    s[i * m + j] -= l * s[k * m + j];
                }
            }
        }
        true
    }
    /// x ← A⁻¹ x (x of length n + m), with the factor of [`BorderedBand::factor`].
    pub fn solve(&self, x: &mut [f64]) {
        let (n, m) = (self.band.n, self.m);
        let (xi, xb) = x.split_at_mut(n);
        self.band.solve(xi);
        for k in 0..m {
            let fy: f64 = self.row[k * n..(k + 1) * n].iter().zip(xi.iter()).map(|(a, b)| a * b).sum();
            xb[k] -= fy;
        }
        let s = &self.schur;
        for k in 0..m {
            xb.swap(k, self.piv[k]);
        }
        for i in 0..m {
            for j in 0..i {
                xb[i] -= s[i * m + j] * xb[j];
            }
        }
        for i in (0..m).rev() {
            for j in i + 1..m {
                xb[i] -= s[i * m + j] * xb[j];
            }
            xb[i] /= s[i * m + i];
        }
        for k in 0..m {
            let zk = &self.z[k * n..(k + 1) * n];
            for i in 0..n {
                xi[i] -= zk[i] * xb[k];
            }
        }
    }
}
