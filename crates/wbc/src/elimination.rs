//! Exact elimination of the reduced QP's equalities ([`Elimination`]).
//!
//! The reduced problem ([`crate::reduced`]) has variables y = (ν̇, f) and 6 + 6 n_c
//! equality rows: the six floating-base rows of the dynamics and six contact-acceleration
//! rows per active foot. They are solved for exactly every step, leaving an affine
//! parametrisation y = Z z + z₀ by 46 = n_a free variables z and no equality at all:
//!
//! * foot 1 (the first active foot): its contact rows J₁,b ν̇_b + J₁,a ν̇_a = c₁ give the
//!   base acceleration, ν̇_b = J₁,b⁻¹ (c₁ − J₁,a ν̇_a) (J₁,b, the 6 × 6 base-to-sole map,
//!   is invertible);
//! * foot 2 (when both are active): substituting ν̇_b into its contact rows leaves
//!   K ν̇_S = e on the legs' DoFs S (K = J₂,S − J₂,b J₁,b⁻¹ J₁,S, 6 × |S|); with the QR
//!   factorisation Kᵀ = [Q₁ Q₂] [R; 0], ν̇_S = Q₁ R⁻ᵀ e + Q₂ w (w ∈ ℝ^{|S|−6}), an
//!   orthonormal null-space basis that stays well conditioned near straight knees;
//! * the floating-base rows J₁,bᵀ f₁ = M_b ν̇ + h_b − J₂,bᵀ f₂ give foot 1's wrench.
//!
//! z = (ν̇ of the actuated DoFs outside S, w, f₂). Each row of Z is either a unit row
//! (y_i is one z_j) or a dense row (ν̇_b, ν̇_S, f₁); the cost and the inequalities are
//! written directly in z from the rows of their terms ([`Elimination::row`]).

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector6};

use crate::constraints::contact::WRENCH_ROWS;
use crate::formulation::{Layout, Terms};
use crate::reduced::ReducedQp;

/// Marker of a dense row of Z in [`Elimination::unit`].
const DENSE: usize = usize::MAX;

/// Relative size under which a diagonal entry of R counts as zero (foot 2's contact rows
/// dependent on foot 1's: both legs singular in the same direction).
const RANK_TOLERANCE: f64 = 1e-12;

/// The parametrisation y = Z z + z₀ of one structure (active feet) and its current values.
#[derive(Debug, Clone)]
pub struct Elimination {
    /// Number of y variables (nv + 6 n_c).
    pub ny: usize,
    /// Number of z variables (n_a).
    pub nz: usize,
    nv: usize,
    /// Foot in slot 0 and, if both are active, slot 1.
    feet: Vec<usize>,
    /// ν̇ columns in the null-space block S (foot 2's contact rows), ascending.
    legs: Vec<usize>,
    /// Actuated ν̇ columns of foot 1's Jacobian (those ν̇_b depends on).
    foot1_cols: Vec<usize>,
    /// Per y row: the z index of a unit row, or [`DENSE`].
    pub unit: Vec<usize>,
    /// Z, row-major (ny × nz); unit rows are stored too.
    pub z: Vec<f64>,
    /// Per dense row of Z, the columns [lo, hi) outside which it is zero (the base and
    /// leg rows depend on the null-space coordinates w only): [`Elimination::add_row`]
    /// skips the rest, which would add exact zeros.
    range: Vec<(usize, usize)>,
    /// z₀ (ny).
    pub z0: Vec<f64>,
    /// Q of the QR of Kᵀ, column-major (|S| × |S|).
    q: Vec<f64>,
    /// Kᵀ, then R, column-major (|S| × 6).
    kt: Vec<f64>,
    /// Scratch of one z row.
    scratch: Vec<f64>,
    /// Scratch of a Householder vector (|S|).
    hv: Vec<f64>,
    /// Scratch: M_b Z + h_b − J₂,bᵀ f₂ rows (6 × nz, row-major).
    base: Vec<f64>,
}

impl Elimination {
    /// The parametrisation for a layout (active feet) and the sole Jacobians' supports.
    pub fn new(layout: &Layout, foot_support: &[Vec<usize>; 2]) -> Self {
        let (nv, na) = (layout.nv, layout.na);
        let feet = layout.feet.clone();
        let nc = feet.len();
        let ny = nv + 6 * nc;
        let actuated =
            |s: &[usize]| -> Vec<usize> { s.iter().copied().filter(|&c| c >= 6).collect() };
        let foot1_cols = actuated(&foot_support[feet[0]]);
        let legs: Vec<usize> = if nc == 2 {
            let mut s = actuated(&foot_support[feet[0]]);
            s.extend(actuated(&foot_support[feet[1]]));
            s.sort_unstable();
            s.dedup();
            s
        } else {
            Vec::new()
        };
        let mut unit = vec![DENSE; ny];
        let mut k = 0;
        for (c, slot) in unit.iter_mut().enumerate().take(nv).skip(6) {
            if legs.binary_search(&c).is_err() {
                *slot = k;
                k += 1;
            }
        }
        let n_w = legs.len().saturating_sub(6);
        if nc == 2 {
            for r in 0..6 {
                unit[nv + 6 + r] = k + n_w + r;
            }
        }
        let nz = na;
        debug_assert_eq!(k + n_w + if nc == 2 { 6 } else { 0 }, nz);
        let mut z = vec![0.0; ny * nz];
        for (i, &u) in unit.iter().enumerate() {
            if u != DENSE {
                z[i * nz + u] = 1.0;
            }
        }
        let s = legs.len();
        Elimination {
            ny,
            nz,
            nv,
            feet,
            legs,
            foot1_cols,
            unit,
            z,
            range: vec![(0, nz); ny],
            z0: vec![0.0; ny],
            q: vec![0.0; s * s],
            kt: vec![0.0; s * 6],
            scratch: vec![0.0; nz],
            hv: vec![0.0; s],
            base: vec![0.0; 6 * nz],
        }
    }

    /// Row i of Z.
    #[inline]
    pub fn z_row(&self, i: usize) -> &[f64] {
        &self.z[i * self.nz..(i + 1) * self.nz]
    }

    /// Adds `a` · (row i of Z) into `out` and returns `a` · z₀,i.
    #[inline]
    pub fn add_row(&self, i: usize, a: f64, out: &mut [f64]) -> f64 {
        let u = self.unit[i];
        if u != DENSE {
            out[u] += a;
        } else {
            let (lo, hi) = self.range[i];
            for (o, z) in out[lo..hi].iter_mut().zip(&self.z_row(i)[lo..hi]) {
                *o += a * z;
            }
        }
        a * self.z0[i]
    }

    /// Writes the z row of the y row Σ a_c y_c (the pairs (c, a_c)) into `out`; returns
    /// its offset Σ a_c z₀,c.
    pub fn row(&self, pairs: impl Iterator<Item = (usize, f64)>, out: &mut [f64]) -> f64 {
        out.fill(0.0);
        pairs.map(|(c, a)| self.add_row(c, a, out)).sum()
    }

    /// Solves the equalities at the current terms: writes Z's dense rows and z₀. False
    /// when foot 1's base-to-sole map is singular or foot 2's contact rows are dependent
    /// on foot 1's.
    pub fn update(&mut self, mass: &DMatrix<f64>, bias: &DVector<f64>, t: &Terms) -> bool {
        let j1 = &t.contact_jac[self.feet[0]];
        let j1b: Matrix6<f64> = j1.fixed_columns::<6>(0).into_owned();
        let Some(p) = j1b.try_inverse() else {
            return false;
        };
        self.z0.fill(0.0);
        if self.feet.len() == 2 && !self.null_space(&p, t) {
            return false;
        }
        self.base_rows(&p, j1, &t.contact_rhs[self.feet[0]]);
        self.wrench_rows(&p, mass, bias, t);
        true
    }

    /// ν̇_b = P (c₁ − J₁,a ν̇_a), P = J₁,b⁻¹ (rows 0..6 of Z).
    fn base_rows(&mut self, p: &Matrix6<f64>, j1: &Matrix6xX<f64>, c1: &Vector6<f64>) {
        let nz = self.nz;
        let mut row = std::mem::take(&mut self.scratch);
        let pc = p * c1;
        for r in 0..6 {
            row.fill(0.0);
            let mut off = 0.0;
            for &c in &self.foot1_cols {
                let pj: f64 = (0..6).map(|k| p[(r, k)] * j1[(k, c)]).sum();
                off += self.add_row(c, -pj, &mut row);
            }
            self.z[r * nz..(r + 1) * nz].copy_from_slice(&row);
            self.z0[r] = pc[r] + off;
            self.range[r] = nonzero_range(self.z_row(r));
        }
        self.scratch = row;
    }

    /// f₁ = Pᵀ (M_b ν̇ + h_b − J₂,bᵀ f₂) (the rows of f₁ in Z).
    fn wrench_rows(
        &mut self,
        p: &Matrix6<f64>,
        mass: &DMatrix<f64>,
        bias: &DVector<f64>,
        t: &Terms,
    ) {
        let (nv, nz) = (self.nv, self.nz);
        let mut base = std::mem::take(&mut self.base);
        let mut base0 = Vector6::zeros();
        base.fill(0.0);
        for i in 0..6 {
            let out = &mut base[i * nz..(i + 1) * nz];
            let mut off = bias[i];
            for c in 0..nv {
                off += self.add_row(c, mass[(i, c)], out);
            }
            if self.feet.len() == 2 {
                let j2 = &t.contact_jac[self.feet[1]];
                for k in 0..6 {
                    off += self.add_row(nv + 6 + k, -j2[(k, i)], out);
                }
            }
            base0[i] = off;
        }
        for r in 0..6 {
            let i = nv + r;
            let row = &mut self.z[i * nz..(i + 1) * nz];
            row.fill(0.0);
            let mut off = 0.0;
            for k in 0..6 {
                let a = p[(k, r)];
                for (o, b) in row.iter_mut().zip(&base[k * nz..(k + 1) * nz]) {
                    *o += a * b;
                }
                off += a * base0[k];
            }
            self.z0[i] = off;
            self.range[i] = nonzero_range(self.z_row(i));
        }
        self.base = base;
    }

    /// Foot 2's contact rows after ν̇_b: K ν̇_S = e; Householder QR of Kᵀ, then
    /// ν̇_S = Q₁ R⁻ᵀ e + Q₂ w (the rows of S in Z). False when R is singular.
    fn null_space(&mut self, p: &Matrix6<f64>, t: &Terms) -> bool {
        let (j1, j2) = (&t.contact_jac[self.feet[0]], &t.contact_jac[self.feet[1]]);
        let tm = j2.fixed_columns::<6>(0) * p; // J₂,b J₁,b⁻¹
        let e = t.contact_rhs[self.feet[1]] - tm * t.contact_rhs[self.feet[0]];
        let s = self.legs.len();
        // Kᵀ, column-major |S| × 6: Kᵀ[i, r] = J₂[r, S_i] − (T J₁)[r, S_i].
        for (i, &c) in self.legs.iter().enumerate() {
            let k = j2.column(c) - tm * j1.column(c);
            for r in 0..6 {
                self.kt[i + s * r] = k[r];
            }
        }
        if !householder_qr(&mut self.kt, &mut self.q, &mut self.hv, s, 6) {
            return false;
        }
        // u = R⁻ᵀ e (Rᵀ lower triangular), ν̇_S,0 = Q₁ u.
        let mut u = Vector6::zeros();
        for r in 0..6 {
            let mut v = e[r];
            for k in 0..r {
                v -= self.kt[k + s * r] * u[k];
            }
            u[r] = v / self.kt[r + s * r];
        }
        let nz = self.nz;
        let w0 = nz - 6 - (s - 6); // first w column
        for (i, &c) in self.legs.iter().enumerate() {
            self.z0[c] = (0..6).map(|k| self.q[i + s * k] * u[k]).sum();
            let row = &mut self.z[c * nz..(c + 1) * nz];
            row.fill(0.0);
            for k in 6..s {
                row[w0 + k - 6] = self.q[i + s * k];
            }
            self.range[c] = nonzero_range(self.z_row(c));
        }
        true
    }
}

/// The columns [lo, hi) outside which `row` is zero.
fn nonzero_range(row: &[f64]) -> (usize, usize) {
    let lo = row.iter().position(|&x| x != 0.0).unwrap_or(0);
    let hi = row.iter().rposition(|&x| x != 0.0).map_or(lo, |k| k + 1);
    (lo, hi)
}

/// Householder QR of the column-major m × n matrix `a` (m ≥ n): R in its upper triangle,
/// the full orthogonal Q (m × m, column-major) in `q`; `v` is a scratch of m entries. False when a diagonal entry of R
/// is below [`RANK_TOLERANCE`] relative to the largest column.
fn householder_qr(a: &mut [f64], q: &mut [f64], v: &mut [f64], m: usize, n: usize) -> bool {
    let scale = (0..n)
        .map(|c| {
            a[c * m..(c + 1) * m]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    q.fill(0.0);
    for i in 0..m {
        q[i + m * i] = 1.0;
    }
    for k in 0..n {
        let col = &a[k * m..(k + 1) * m];
        let norm = col[k..].iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm <= RANK_TOLERANCE * scale {
            return false;
        }
        let alpha = if col[k] > 0.0 { -norm } else { norm };
        let len = m - k;
        v[..len].copy_from_slice(&col[k..]);
        v[0] -= alpha;
        let vv: f64 = v[..len].iter().map(|x| x * x).sum();
        // a ← (I − 2vvᵀ/vᵀv) a on rows k.., columns k..
        for c in k..n {
            let colc = &mut a[c * m + k..(c + 1) * m];
            let d: f64 = colc.iter().zip(&v[..len]).map(|(x, y)| x * y).sum::<f64>() * 2.0 / vv;
            for (x, y) in colc.iter_mut().zip(&v[..len]) {
                *x -= d * y;
            }
        }
        // Q ← Q (I − 2vvᵀ/vᵀv) on columns k..
        for r in 0..m {
            let d: f64 = (0..len).map(|i| q[r + m * (k + i)] * v[i]).sum::<f64>() * 2.0 / vv;
            for i in 0..len {
                q[r + m * (k + i)] -= d * v[i];
            }
        }
    }
    true
}

/// The weighted rows of the cost in z, stacked: Σ_r w_r (a_rᵀ z + o_r)².
#[derive(Debug, Clone, Default)]
struct CostRows {
    /// Rows a_r, row-major (capacity × nz).
    a: Vec<f64>,
    /// The columns of each row's nonzero entries, ascending (capacity × nz; the first
    /// `nnz[r]` of row r).
    idx: Vec<usize>,
    nnz: Vec<usize>,
    w: Vec<f64>,
    o: Vec<f64>,
    n: usize,
}

impl CostRows {
    /// Appends the row `a` with weight `w` and offset `o`.
    fn push(&mut self, nz: usize, a: &[f64], w: f64, o: f64) {
        let n = self.n;
        self.a[n * nz..(n + 1) * nz].copy_from_slice(a);
        let idx = &mut self.idx[n * nz..(n + 1) * nz];
        let mut k = 0;
        for (c, &x) in a.iter().enumerate() {
            if x != 0.0 {
                idx[k] = c;
                k += 1;
            }
        }
        self.nnz[n] = k;
        self.w[n] = w;
        self.o[n] = o;
        self.n += 1;
    }
}

/// A row with more nonzeros than this share of its length is accumulated into H as a
/// dense row (contiguous updates), a sparser one through its nonzero columns only.
const SPARSE_SHARE: f64 = 0.6;

/// What the problem in z is written from.
pub struct Sources<'a> {
    /// Layout of the full problem.
    pub layout: &'a Layout,
    /// Support of each row of B.
    pub b_support: &'a [Vec<usize>],
    /// B = [M_a | −J_c,aᵀ], row-major (na × ny).
    pub b: &'a [f64],
    /// The step's rigid-body terms.
    pub data: &'a dhm::Data,
    /// The step's task and constraint terms.
    pub t: &'a Terms,
}

/// The problem of [`crate::reduced`] written in z (no equality rows) and the workspaces
/// that build it.
#[derive(Debug, Clone)]
pub struct EliminatedQp {
    /// The parametrisation y = Z z + z₀.
    pub elim: Elimination,
    rows: CostRows,
    /// B Z, row-major (na × nz), and B z₀ + h_a.
    bz: Vec<f64>,
    bz0: Vec<f64>,
    /// Task rows in z, row-major (task rows × nz), and their offsets J z₀ − target.
    tz: Vec<f64>,
    tz0: Vec<f64>,
}

impl EliminatedQp {
    /// Workspaces and the constant parts of the problem in z (`r` is resized).
    pub fn new(layout: &Layout, foot_support: &[Vec<usize>; 2], task_rows: usize) -> Self {
        let elim = Elimination::new(layout, foot_support);
        let nz = elim.nz;
        let cap = elim.ny + layout.na + task_rows;
        EliminatedQp {
            rows: CostRows {
                a: vec![0.0; cap * nz],
                idx: vec![0; cap * nz],
                nnz: vec![0; cap],
                w: vec![0.0; cap],
                o: vec![0.0; cap],
                n: 0,
            },
            bz: vec![0.0; layout.na * nz],
            bz0: vec![0.0; layout.na],
            tz: vec![0.0; task_rows * nz],
            tz0: vec![0.0; task_rows],
            elim,
        }
    }

    /// The problem in z, sized, with the variable bounds' indices set.
    pub fn problem(&self, layout: &Layout) -> ReducedQp {
        let e = &self.elim;
        let nz = e.nz;
        let n_in = WRENCH_ROWS * layout.feet.len() + 2 * layout.na + 2 * e.legs.len();
        let bounds = (6..layout.nv)
            .filter(|&c| e.unit[c] != DENSE)
            .map(|c| (e.unit[c], 0.0, 0.0))
            .collect();
        // The unit rows of Z (ν̇ outside S, f₂) recover as they are: written once here,
        // [`EliminatedQp::recovery`] writes the others every step.
        let mut rec_mat = DMatrix::zeros(layout.n, nz);
        for (i, &u) in e.unit.iter().enumerate() {
            if u != DENSE {
                let x_row = if i < layout.nv {
                    i
                } else {
                    layout.c_f + i - layout.nv
                };
                rec_mat[(x_row, u)] = 1.0;
            }
        }
        ReducedQp {
            ny: nz,
            h: DMatrix::zeros(nz, nz),
            g: DVector::zeros(nz),
            ce: Vec::new(),
            de: Vec::new(),
            ci: vec![0.0; n_in * nz],
            di: vec![0.0; n_in],
            bounds,
            rec_mat,
            rec_off: DVector::zeros(layout.n),
        }
    }

    /// Writes the current problem in z into `r`; false (with `r` left non-finite) when
    /// the equalities cannot be eliminated ([`Elimination::update`]).
    pub fn fill(&mut self, s: &Sources, r: &mut ReducedQp) -> bool {
        if !self.elim.update(&s.data.mass_matrix, &s.data.bias, s.t) {
            r.h.fill(f64::NAN);
            return false;
        }
        self.torque_rows(s);
        self.task_rows(s);
        self.cost(s, r);
        self.inequalities(s, r);
        self.recovery(s, r);
        true
    }

    /// B Z and B z₀ + h_a.
    fn torque_rows(&mut self, s: &Sources) {
        let (nz, ny) = (self.elim.nz, self.elim.ny);
        for k in 0..s.layout.na {
            let brow = &s.b[k * ny..(k + 1) * ny];
            let out = &mut self.bz[k * nz..(k + 1) * nz];
            let off = self
                .elim
                .row(s.b_support[k].iter().map(|&c| (c, brow[c])), out);
            self.bz0[k] = off + s.data.bias[6 + k];
        }
    }

    /// J Z and J z₀ − target of every task row.
    fn task_rows(&mut self, s: &Sources) {
        let nz = self.elim.nz;
        let mut i = 0;
        for task in &s.t.tasks {
            for r in 0..task.rows() {
                let out = &mut self.tz[i * nz..(i + 1) * nz];
                let off = self
                    .elim
                    .row(task.cols.iter().map(|&c| (c, task.jac[(r, c)])), out);
                self.tz0[i] = off - task.target[r];
                i += 1;
            }
        }
    }

    /// H and g: the diagonal terms (unit rows straight onto H's diagonal, dense rows
    /// stacked), the torque rows, the task rows; then H = Σ w_r a_r a_rᵀ, g = Σ w_r o_r a_r
    /// (lower triangle of H only: the Cholesky factorisation reads no more).
    fn cost(&mut self, s: &Sources, r: &mut ReducedQp) {
        let (l, t) = (s.layout, s.t);
        let e = &self.elim;
        let nz = e.nz;
        r.h.fill(0.0);
        r.g.fill(0.0);
        let rows = &mut self.rows;
        rows.n = 0;
        let mut push = |a: &[f64], w: f64, o: f64| rows.push(nz, a, w, o);
        for i in 0..e.ny {
            let (p, q) = if i < l.nv {
                (t.p_dv[i], t.q_dv[i])
            } else {
                (t.p_f, 0.0)
            };
            let u = e.unit[i];
            if u != DENSE {
                r.h[(u, u)] += p;
                r.g[u] += q;
            } else {
                if q != 0.0 {
                    for (g, z) in r.g.iter_mut().zip(e.z_row(i)) {
                        *g += q * z;
                    }
                }
                push(e.z_row(i), p, e.z0[i]);
            }
        }
        for k in 0..l.na {
            push(&self.bz[k * nz..(k + 1) * nz], t.p_tau[k], self.bz0[k]);
        }
        let mut i = 0;
        for task in &t.tasks {
            for _ in 0..task.rows() {
                if task.weight != 0.0 {
                    push(&self.tz[i * nz..(i + 1) * nz], task.weight, self.tz0[i]);
                }
                i += 1;
            }
        }
        // g += Σ w o a; H += Σ w a aᵀ on the lower triangle (nalgebra's gemm would hand
        // this size to matrixmultiply, which allocates its packing buffers on every call
        // and was no faster here). Every entry sums its terms in the order of the rows
        // either way; the sparse path only leaves out the products with a zero factor.
        let h = r.h.as_mut_slice();
        let dense_from = (SPARSE_SHARE * nz as f64) as usize;
        for k in 0..rows.n {
            let (w, a) = (rows.w[k], &rows.a[k * nz..(k + 1) * nz]);
            if w == 0.0 {
                continue;
            }
            let wo = w * rows.o[k];
            let idx = &rows.idx[k * nz..k * nz + rows.nnz[k]];
            if idx.len() > dense_from {
                for &c in idx {
                    let ac = a[c];
                    r.g[c] += wo * ac;
                    let wc = w * ac;
                    for (x, y) in h[c * nz + c..(c + 1) * nz].iter_mut().zip(&a[c..]) {
                        *x += wc * y;
                    }
                }
            } else {
                for (p, &c) in idx.iter().enumerate() {
                    let ac = a[c];
                    r.g[c] += wo * ac;
                    let wc = w * ac;
                    let col = &mut h[c * nz..(c + 1) * nz];
                    for &d in &idx[p..] {
                        col[d] += wc * a[d];
                    }
                }
            }
        }
    }

    /// Wrench rows, ±τ rows, the acceleration bounds of S as rows; the other acceleration
    /// bounds as variable bounds.
    fn inequalities(&mut self, s: &Sources, r: &mut ReducedQp) {
        let (l, t) = (s.layout, s.t);
        let e = &self.elim;
        let nz = e.nz;
        let mut k = 0;
        for (slot, &foot) in l.feet.iter().enumerate() {
            for i in 0..WRENCH_ROWS {
                let g = &t.wrench_g[foot];
                let out = &mut r.ci[k * nz..(k + 1) * nz];
                let off = e.row((0..6).map(|c| (l.nv + 6 * slot + c, g[(i, c)])), out);
                r.di[k] = t.wrench_rhs[foot][i] - off;
                k += 1;
            }
        }
        for j in 0..l.na {
            let src = &self.bz[j * nz..(j + 1) * nz];
            r.ci[k * nz..(k + 1) * nz].copy_from_slice(src);
            for (o, v) in r.ci[(k + 1) * nz..(k + 2) * nz].iter_mut().zip(src) {
                *o = -v;
            }
            r.di[k] = t.tau_max[j] - self.bz0[j];
            r.di[k + 1] = t.tau_max[j] + self.bz0[j];
            k += 2;
        }
        for &c in &e.legs {
            let src = e.z_row(c);
            r.ci[k * nz..(k + 1) * nz].copy_from_slice(src);
            for (o, v) in r.ci[(k + 1) * nz..(k + 2) * nz].iter_mut().zip(src) {
                *o = -v;
            }
            r.di[k] = t.acc_ub[c - 6] - e.z0[c];
            r.di[k + 1] = e.z0[c] - t.acc_lb[c - 6];
            k += 2;
        }
        let mut b = 0;
        for c in 6..l.nv {
            if e.unit[c] != DENSE {
                r.bounds[b] = (e.unit[c], t.acc_lb[c - 6], t.acc_ub[c - 6]);
                b += 1;
            }
        }
    }

    /// x = rec_mat z + rec_off: ν̇ and f from Z, τ from B Z, slacks from the task rows.
    fn recovery(&mut self, s: &Sources, r: &mut ReducedQp) {
        let l = s.layout;
        let e = &self.elim;
        let nz = e.nz;
        let mut put = |x_row: usize, src: &[f64], off: f64| {
            for (c, v) in src.iter().enumerate() {
                r.rec_mat[(x_row, c)] = *v;
            }
            r.rec_off[x_row] = off;
        };
        for i in (0..l.nv).filter(|&i| e.unit[i] == DENSE) {
            put(i, e.z_row(i), e.z0[i]);
        }
        for i in (0..6 * l.feet.len()).filter(|&i| e.unit[l.nv + i] == DENSE) {
            put(l.c_f + i, e.z_row(l.nv + i), e.z0[l.nv + i]);
        }
        for k in 0..l.na {
            put(l.c_tau + k, &self.bz[k * nz..(k + 1) * nz], self.bz0[k]);
        }
        for i in 0..self.tz0.len() {
            put(l.c_s + i, &self.tz[i * nz..(i + 1) * nz], self.tz0[i]);
        }
    }
}
