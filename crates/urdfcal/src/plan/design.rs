//! The optimal-design maths on per-pose Jacobian blocks (no robot in here).
//!
//! A design is a set of candidate poses; pose `c` contributes the 3×p block `J_c`
//! (column-scaled, σ = 1) and the design's information is
//! `M = ε I + Σ_{c ∈ design} J_cᵀ J_c` with the regularisation [`EPSILON`] (one
//! millionth of an average pose: the column scaling makes an average candidate add 1 to
//! each diagonal entry), so that `log det M` is finite for any design and the greedy
//! start is well defined.
//!
//! * **D-criterion** `log det M` ([`log_det`], by Cholesky).
//! * **O4** (observability index) `λ_min(M) / √λ_max(M)` = `σ_min² / σ_max` of the
//!   stacked scaled Jacobian ([`o4`]).
//! * **Greedy** ([`greedy`]): add, one at a time, the candidate of largest gain
//!   `log det(M + JᵀJ) − log det M = log det(I₃ + J M⁻¹ Jᵀ)` (matrix determinant
//!   lemma), evaluated for every candidate at once as `log det(I₃ + XᵀX)` with
//!   `X = L⁻¹ Jᵀ`, `M = L Lᵀ`.
//! * **Exchange** ([`exchange`], Fedorov-style): for each design pose `i` in turn, with
//!   `M₋ᵢ = M − J_iᵀJ_i`, swap in the candidate `c` outside the design with the largest
//!   criterion of `M₋ᵢ + J_cᵀJ_c` when it beats keeping `i` (for D: compare
//!   `log det(I₃ + J_c M₋ᵢ⁻¹ J_cᵀ)` with the same for `i`); passes over the design
//!   until one makes no swap, at most `max_passes`. Every accepted swap strictly
//!   increases the criterion, so the criterion never decreases.

use nalgebra::{DMatrix, Matrix3};

/// The regularisation `ε` of the information (column-scaled units).
pub const EPSILON: f64 = 1e-6;

/// The design criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Criterion {
    /// D-optimal: `log det M`.
    D,
    /// The observability index O4 = `σ_min² / σ_max` (greedy start by D).
    O4,
}

impl Criterion {
    /// Every criterion.
    pub const ALL: [Criterion; 2] = [Criterion::D, Criterion::O4];

    /// The command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Criterion::D => "d",
            Criterion::O4 => "o4",
        }
    }

    /// One line on the criterion.
    pub fn description(self) -> &'static str {
        match self {
            Criterion::D => "D-optimal: log-determinant of the column-scaled information",
            Criterion::O4 => "observability index O4 = sigma_min^2 / sigma_max (greedy start by D)",
        }
    }
}

impl std::str::FromStr for Criterion {
    type Err = crate::names::ParseNameError;
    /// The command-line spelling, case-insensitive.
    fn from_str(s: &str) -> Result<Criterion, Self::Err> {
        crate::names::parse_name(s, "criterion", &Criterion::ALL, Criterion::as_str)
    }
}

/// `ε I + Σ_{c ∈ design} J_cᵀJ_c` of the blocks `blocks` (3×p each).
pub fn information(blocks: &[DMatrix<f64>], design: &[usize], p: usize) -> DMatrix<f64> {
    let mut m = DMatrix::<f64>::identity(p, p) * EPSILON;
    for &c in design {
        m.gemm_tr(1.0, &blocks[c], &blocks[c], 1.0);
    }
    m
}

/// `log det m` of a symmetric positive definite matrix (−∞ when it is not).
pub fn log_det(m: &DMatrix<f64>) -> f64 {
    match m.clone().cholesky() {
        Some(ch) => 2.0 * ch.l_dirty().diagonal().iter().map(|v| v.ln()).sum::<f64>(),
        None => f64::NEG_INFINITY,
    }
}

/// O4 = `λ_min / √λ_max` of a symmetric positive semi-definite matrix.
pub fn o4(m: &DMatrix<f64>) -> f64 {
    let ev = m.clone().symmetric_eigenvalues();
    let max = ev.iter().copied().fold(0.0, f64::max);
    let min = ev.iter().copied().fold(f64::INFINITY, f64::min).max(0.0);
    if max > 0.0 {
        min / max.sqrt()
    } else {
        0.0
    }
}

/// The criterion of the design `design`.
pub fn criterion(blocks: &[DMatrix<f64>], design: &[usize], p: usize, c: Criterion) -> f64 {
    let m = information(blocks, design, p);
    match c {
        Criterion::D => log_det(&m),
        Criterion::O4 => o4(&m),
    }
}

/// `log det(I₃ + J_c M⁻¹ J_cᵀ)` of every block, `M` positive definite.
pub fn gains(blocks: &[DMatrix<f64>], m: &DMatrix<f64>) -> Vec<f64> {
    let p = m.nrows();
    let l = m
        .clone()
        .cholesky()
        .expect("the regularised information is positive definite")
        .unpack();
    // X = L⁻¹ [J_1ᵀ J_2ᵀ ...] in one triangular solve.
    let mut x = DMatrix::<f64>::zeros(p, 3 * blocks.len());
    for (c, b) in blocks.iter().enumerate() {
        x.columns_mut(3 * c, 3).copy_from(&b.transpose());
    }
    l.solve_lower_triangular_mut(&mut x);
    (0..blocks.len())
        .map(|c| {
            let xc = x.columns(3 * c, 3);
            let g: Matrix3<f64> = Matrix3::identity() + xc.transpose() * xc;
            g.determinant().ln()
        })
        .collect()
}

/// Greedy D-optimal selection of `n` distinct blocks, starting from `ε I`; ties go to
/// the lowest index. `n` is at most the number of blocks.
pub fn greedy(blocks: &[DMatrix<f64>], n: usize, p: usize) -> Vec<usize> {
    let mut m = DMatrix::<f64>::identity(p, p) * EPSILON;
    let mut chosen = Vec::with_capacity(n);
    let mut used = vec![false; blocks.len()];
    for _ in 0..n.min(blocks.len()) {
        let g = gains(blocks, &m);
        let best = (0..blocks.len())
            .filter(|&c| !used[c])
            .max_by(|&a, &b| g[a].total_cmp(&g[b]).then(b.cmp(&a)))
            .expect("a candidate is left");
        used[best] = true;
        chosen.push(best);
        m.gemm_tr(1.0, &blocks[best], &blocks[best], 1.0);
    }
    chosen
}

/// What [`exchange`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Exchange {
    /// The design after the exchange.
    pub design: Vec<usize>,
    /// Passes over the design.
    pub passes: usize,
    /// Swaps accepted.
    pub swaps: usize,
    /// The criterion before and after.
    pub before: f64,
    /// The criterion after.
    pub after: f64,
}

/// Fedorov-style exchange of `design` against the other blocks (see the module docs),
/// at most `max_passes` passes.
pub fn exchange(
    blocks: &[DMatrix<f64>],
    design: &[usize],
    p: usize,
    crit: Criterion,
    max_passes: usize,
) -> Exchange {
    let mut d = design.to_vec();
    let mut used = vec![false; blocks.len()];
    for &c in &d {
        used[c] = true;
    }
    let before = criterion(blocks, &d, p, crit);
    let mut current = before;
    let (mut passes, mut swaps) = (0, 0);
    while passes < max_passes {
        passes += 1;
        let mut swapped = false;
        for k in 0..d.len() {
            let i = d[k];
            let mut m = information(blocks, &d, p);
            m.gemm_tr(-1.0, &blocks[i], &blocks[i], 1.0);
            let best = match crit {
                Criterion::D => {
                    let g = gains(blocks, &m);
                    let base = log_det(&m);
                    best_outside(&used, |c| base + g[c])
                }
                Criterion::O4 => best_outside(&used, |c| {
                    let mut mc = m.clone();
                    mc.gemm_tr(1.0, &blocks[c], &blocks[c], 1.0);
                    o4(&mc)
                }),
            };
            if let Some((c, value)) = best {
                if value > current + 1e-12 * current.abs().max(1.0) {
                    used[i] = false;
                    used[c] = true;
                    d[k] = c;
                    current = value;
                    swaps += 1;
                    swapped = true;
                }
            }
        }
        if !swapped {
            break;
        }
    }
    Exchange {
        design: d,
        passes,
        swaps,
        before,
        after: current,
    }
}

/// The block outside the design with the largest `value` (lowest index on ties).
fn best_outside(used: &[bool], value: impl Fn(usize) -> f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (c, &u) in used.iter().enumerate() {
        if u {
            continue;
        }
        let v = value(c);
        if best.is_none_or(|(_, b)| v > b) {
            best = Some((c, v));
        }
    }
    best
}
