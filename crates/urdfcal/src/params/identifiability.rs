//! Identifiability of parameters from a stacked measurement Jacobian.
//!
//! `J` is `m x n` (rows = measured coordinates, columns = parameters). Parameters are
//! identifiable from the measurements iff the columns of `J` are linearly independent.
//!
//! 1. **Scaling.** Each column is divided by its norm (`J_s = J S⁻¹`), so every decision
//!    below is invariant to the units of the parameters. A column whose norm is at most
//!    `zero_column_tol` times the largest column norm is a zero column: that parameter
//!    has no effect on the measurements.
//! 2. **Rank.** The singular values of `J_s` (of `R` from a QR of `J_s` when `m > 2n`,
//!    which has the same singular values and right singular vectors) give the numerical
//!    rank `r = #{σ_i > rank_tol · σ_max}`. The default `rank_tol = 1e-8` sits in the gap
//!    between the two cases met in practice: an exact dependency computed in double
//!    precision leaves `σ_i / σ_max ≈ 1e-16 … 1e-12`, while a genuinely (if weakly)
//!    identifiable parameter of a calibration keeps `σ_i / σ_max ≳ 1e-6`. A direction
//!    with `σ_i / σ_max ≤ 1e-8` would amplify measurement noise by `1e8` anyway.
//! 3. **Null space.** The right singular vectors of the zero singular values span the
//!    null space `N`; `P = N Nᵀ` is its projector. `P_kk` is the share of parameter `k` in
//!    the null space (0: identifiable, 1: no effect at all), and `P_jk ≠ 0` means `j` and
//!    `k` are confounded. `P` does not depend on the choice of basis of `N`.
//! 4. **Which parameters to fix.** Columns are visited in the caller's priority order
//!    (unlisted columns follow in index order); a column is fixed if the remaining
//!    columns without it keep the same rank (it lies in their span), until the remaining
//!    set is full rank. The rank tests run on `B = Σ Vᵀ` (`n x n`, `BᵀB = J_sᵀJ_s`), so a
//!    large `m` costs one SVD. Each fixed column comes with its expression in the kept
//!    columns, `J_s e_f = Σ c_j J_s e_j`, from least squares (the coefficients are in
//!    unit-norm columns, so they are comparable across units). These relations, as unit
//!    vectors, are the deficiencies: a basis of the null space tied to the fixed set.
//! 5. **Near-unidentifiable.** For a kept column the inflation `1 / dist(J_s e_k,
//!    span of the other kept columns) = √[(B_Kᵀ B_K)⁻¹]_kk` is the factor by which
//!    correlation with the other kept parameters multiplies its standard error. Kept
//!    parameters with an inflation above `inflation_threshold` are reported.
//!
//! ```
//! use nalgebra::DMatrix;
//! use urdfcal::params::identifiability::{analyse, IdentOptions};
//!
//! // Column 2 duplicates column 0 (in other units); column 0 comes first in the priority.
//! let j = DMatrix::from_row_slice(4, 3, &[
//!     1.0, 0.0, 2.0,
//!     0.0, 1.0, 0.0,
//!     1.0, 1.0, 2.0,
//!     2.0, 0.0, 4.0,
//! ]);
//! let names: Vec<String> = ["a", "b", "a_mm"].iter().map(|s| s.to_string()).collect();
//! let rep = analyse(&j, &names, &[0, 1, 2], &IdentOptions::default()).unwrap();
//! assert_eq!(rep.rank, 2);
//! assert_eq!(rep.kept, vec![1, 2]);
//! assert_eq!(rep.fixed[0].index, 0);
//! assert_eq!(rep.fixed[0].in_span_of[0].name, "a_mm");
//! ```

use crate::linalg::svd;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Singular values of `j`, descending, by the library's SVD (nalgebra 0.34's own SVD
/// can be wrong for some matrices; this one is checked against a second method).
pub fn singular_values(j: &DMatrix<f64>) -> DVector<f64> {
    svd(j).singular_values
}

/// Options of [`analyse`]. Each field's default is stated in its doc.
#[derive(Debug, Clone, Serialize)]
pub struct IdentOptions {
    /// Singular values of the column-scaled Jacobian `≤ rank_tol · σ_max` count as zero.
    /// Default `1e-8` (see the module docs).
    pub rank_tol: f64,
    /// A column whose norm is `≤ zero_column_tol ·` the largest column norm is a zero
    /// column (the decision is scale-invariant for column scalings within this ratio).
    /// Default `1e-12`.
    pub zero_column_tol: f64,
    /// A coefficient of a dependency (relative to the largest of that dependency, which is
    /// at least 1) or an entry of the null-space projector `P` counts as significant from
    /// this size on. Default `1e-6`.
    pub component_tol: f64,
    /// Kept parameters whose standard-error inflation exceeds this are reported as
    /// near-unidentifiable. Default `100`.
    pub inflation_threshold: f64,
    /// For a near-unidentifiable parameter, the other kept parameters whose coefficient in
    /// its best fit by the others is at least this fraction of the largest are listed.
    /// Default `0.05`.
    pub correlated_tol: f64,
}

impl Default for IdentOptions {
    fn default() -> Self {
        Self {
            rank_tol: 1e-8,
            zero_column_tol: 1e-12,
            component_tol: 1e-6,
            inflation_threshold: 100.0,
            correlated_tol: 0.05,
        }
    }
}

/// A parameter with a coefficient (in unit-norm columns).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Component {
    /// Column of the Jacobian (parameter index in the caller's order).
    pub index: usize,
    /// Name of that column, from the `names` given to [`analyse`].
    pub name: String,
    /// Coefficient on the unit-norm column (dimensionless, comparable across units).
    pub coefficient: f64,
}

/// Why a column was fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum FixReason {
    /// The column is zero: the parameter has no effect on the measurements.
    ZeroColumn,
    /// The column lies in the span of the kept columns.
    InSpan,
}

/// A parameter to fix (not estimate).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixedParam {
    /// Column of the Jacobian (parameter index in the caller's order).
    pub index: usize,
    /// Name of that column.
    pub name: String,
    /// Zero column, or in the span of the kept columns.
    pub reason: FixReason,
    /// `J_s e_f ≈ Σ coefficient · J_s e_j` over kept columns (significant terms, largest
    /// first). Empty for a zero column.
    pub in_span_of: Vec<Component>,
    /// `‖J_s e_f − Σ c_j J_s e_j‖` (0 for an exact dependency; unit-norm columns).
    pub distance: f64,
    /// Human-readable reason, e.g. `"in the span of b (+1), c (-0.5)"`.
    pub message: String,
}

/// One null-space direction: the relation of one fixed column with the kept ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Deficiency {
    /// The fixed column this relation belongs to.
    pub fixed: usize,
    /// Significant components of the unit null vector (in unit-norm columns), largest first.
    pub components: Vec<Component>,
}

/// Identifiability of one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamIdent {
    /// Column of the Jacobian (parameter index in the caller's order).
    pub index: usize,
    /// Name of that column.
    pub name: String,
    /// Norm of its column of `J` (in the column's own units).
    pub column_norm: f64,
    /// `P_kk`: its share in the null space, from 0 (identifiable) to 1 (no effect).
    pub null_space_share: f64,
    /// Parameters it is confounded with (`|P_jk| ≥ component_tol`).
    pub confounded_with: Vec<usize>,
    /// Kept (estimated) or fixed.
    pub kept: bool,
    /// Standard-error inflation among the kept parameters (`None` if fixed).
    pub inflation: Option<f64>,
}

/// A kept parameter that is nearly a combination of other kept ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NearUnidentifiable {
    /// Column of the Jacobian (parameter index in the caller's order).
    pub index: usize,
    /// Name of that column.
    pub name: String,
    /// Factor by which correlation with the other kept parameters multiplies its
    /// standard error (above [`IdentOptions::inflation_threshold`]).
    pub inflation: f64,
    /// Its best fit by the other kept columns (significant terms, largest first).
    pub correlated_with: Vec<Component>,
}

/// Result of [`analyse`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdentReport {
    /// Rows `m` of the Jacobian (measured coordinates).
    pub rows: usize,
    /// Columns `n` of the Jacobian (parameters).
    pub columns: usize,
    /// Singular values of the column-scaled Jacobian, descending (`n` of them; zeros
    /// added when `m < n`).
    pub singular_values: Vec<f64>,
    /// Relative threshold used for the rank.
    pub rank_tol: f64,
    /// Numerical rank of the column-scaled Jacobian: singular values above
    /// `rank_tol · σ_max`.
    pub rank: usize,
    /// `σ_max / σ_min` of the column-scaled kept columns (`None` if nothing is kept).
    pub condition_number: Option<f64>,
    /// Zero columns.
    pub zero_columns: Vec<usize>,
    /// Kept columns, ascending.
    pub kept: Vec<usize>,
    /// Fixed columns, in the order they were fixed.
    pub fixed: Vec<FixedParam>,
    /// One per fixed column (same order).
    pub deficiencies: Vec<Deficiency>,
    /// One per column, in column order.
    pub params: Vec<ParamIdent>,
    /// Kept parameters with inflation above the threshold, by inflation descending.
    pub near_unidentifiable: Vec<NearUnidentifiable>,
}

/// Errors of [`analyse`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IdentError {
    /// The number of names differs from the number of Jacobian columns.
    #[error("{names} parameter names given for a Jacobian with {columns} columns")]
    NameCount {
        /// Number of names given.
        names: usize,
        /// Number of columns of the Jacobian.
        columns: usize,
    },
    /// A priority entry is not a column index.
    #[error("priority entry {index} is not a column (the Jacobian has {columns} columns)")]
    PriorityOutOfRange {
        /// The offending entry.
        index: usize,
        /// Number of columns of the Jacobian.
        columns: usize,
    },
    /// A column is listed twice in the priority.
    #[error("column {index} ({name}) appears twice in the priority list")]
    PriorityDuplicate {
        /// The repeated column.
        index: usize,
        /// Its name.
        name: String,
    },
    /// The Jacobian contains NaN or an infinity.
    #[error("Jacobian entry (row {row}, column {col} = {name}) is not finite ({value})")]
    NonFinite {
        /// Row of the entry (0-based).
        row: usize,
        /// Column of the entry (0-based).
        col: usize,
        /// Name of that column's parameter.
        name: String,
        /// The entry.
        value: f64,
    },
    /// A field of [`IdentOptions`] is out of range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Field name, e.g. `rank_tol`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, e.g. `must lie in (0, 1)`.
        reason: &'static str,
    },
}

fn check_options(o: &IdentOptions) -> Result<(), IdentError> {
    let in_unit = |name, v: f64| {
        if v > 0.0 && v < 1.0 {
            Ok(())
        } else {
            Err(IdentError::InvalidOption {
                name,
                value: v,
                reason: "must lie in (0, 1)",
            })
        }
    };
    in_unit("rank_tol", o.rank_tol)?;
    in_unit("zero_column_tol", o.zero_column_tol)?;
    in_unit("component_tol", o.component_tol)?;
    in_unit("correlated_tol", o.correlated_tol)?;
    if o.inflation_threshold.is_nan() || o.inflation_threshold < 1.0 {
        return Err(IdentError::InvalidOption {
            name: "inflation_threshold",
            value: o.inflation_threshold,
            reason: "must be at least 1",
        });
    }
    Ok(())
}

/// Singular values (descending) of the columns `cols` of `b`.
fn singular_values_of(b: &DMatrix<f64>, cols: &[usize]) -> Vec<f64> {
    if cols.is_empty() {
        return Vec::new();
    }
    svd(&b.select_columns(cols))
        .singular_values
        .iter()
        .copied()
        .collect()
}

fn rank_of(b: &DMatrix<f64>, cols: &[usize], threshold: f64) -> usize {
    singular_values_of(b, cols)
        .iter()
        .filter(|s| **s > threshold)
        .count()
}

/// Below this, a null vector's component on a column counts as zero (the columns are
/// scaled to unit norm; a dependency needing coefficients beyond 1e6 is left to the
/// safeguard pass, which decides on singular values).
const NULL_COMPONENT_TOL: f64 = 1e-6;

/// `min ‖sub c − target‖` with the SVD `dec` of `sub` already computed, truncating
/// singular values `≤ threshold`. Returns `(c, residual norm)`.
fn solve_with(
    dec: &crate::linalg::Svd,
    sub: &DMatrix<f64>,
    target: &DVector<f64>,
    threshold: f64,
) -> (Vec<f64>, f64) {
    let mut c = DVector::zeros(sub.ncols());
    for (i, s) in dec.singular_values.iter().enumerate() {
        if *s > threshold {
            let coef = dec.u.column(i).dot(target) / s;
            c += dec.v.column(i) * coef;
        }
    }
    let resid = (sub * &c - target).norm();
    (c.iter().copied().collect(), resid)
}

/// Least squares `min ‖B_K c − target‖` on columns `cols`, truncating singular values
/// `≤ threshold`. Returns `(c, residual norm)`.
fn least_squares(
    b: &DMatrix<f64>,
    cols: &[usize],
    target: &DVector<f64>,
    threshold: f64,
) -> (Vec<f64>, f64) {
    if cols.is_empty() {
        return (Vec::new(), target.norm());
    }
    let sub = b.select_columns(cols);
    let dec = svd(&sub);
    let mut c = DVector::zeros(cols.len());
    for (i, s) in dec.singular_values.iter().enumerate() {
        if *s > threshold {
            let coef = dec.u.column(i).dot(target) / s;
            c += dec.v.column(i) * coef;
        }
    }
    let resid = (&sub * &c - target).norm();
    (c.iter().copied().collect(), resid)
}

/// Significant components, largest first: `|c| ≥ tol · max(1, max |c|)`.
fn significant(
    pairs: impl IntoIterator<Item = (usize, f64)>,
    names: &[String],
    tol: f64,
    floor_one: bool,
) -> Vec<Component> {
    let pairs: Vec<(usize, f64)> = pairs.into_iter().collect();
    let max = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let scale = if floor_one { max.max(1.0) } else { max };
    let mut out: Vec<Component> = pairs
        .into_iter()
        .filter(|(_, c)| c.abs() >= tol * scale && *c != 0.0)
        .map(|(index, coefficient)| Component {
            index,
            name: names[index].clone(),
            coefficient,
        })
        .collect();
    out.sort_by(|a, b| {
        b.coefficient
            .abs()
            .total_cmp(&a.coefficient.abs())
            .then(a.index.cmp(&b.index))
    });
    out
}

fn describe(components: &[Component]) -> String {
    components
        .iter()
        .map(|c| format!("{} ({:+.4})", c.name, c.coefficient))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Analyse the identifiability of the columns of `j` (see the module docs).
///
/// `names[k]` names column `k`. `priority` lists columns in the order in which they should
/// be fixed when needed (earliest first); columns it leaves out follow in index order.
pub fn analyse(
    j: &DMatrix<f64>,
    names: &[String],
    priority: &[usize],
    opts: &IdentOptions,
) -> Result<IdentReport, IdentError> {
    check_options(opts)?;
    let (m, n) = j.shape();
    if names.len() != n {
        return Err(IdentError::NameCount {
            names: names.len(),
            columns: n,
        });
    }
    let mut seen = vec![false; n];
    for &p in priority {
        if p >= n {
            return Err(IdentError::PriorityOutOfRange {
                index: p,
                columns: n,
            });
        }
        if seen[p] {
            return Err(IdentError::PriorityDuplicate {
                index: p,
                name: names[p].clone(),
            });
        }
        seen[p] = true;
    }
    for c in 0..n {
        for r in 0..m {
            let v = j[(r, c)];
            if !v.is_finite() {
                return Err(IdentError::NonFinite {
                    row: r,
                    col: c,
                    name: names[c].clone(),
                    value: v,
                });
            }
        }
    }
    if n == 0 {
        return Ok(IdentReport {
            rows: m,
            columns: 0,
            singular_values: Vec::new(),
            rank_tol: opts.rank_tol,
            rank: 0,
            condition_number: None,
            zero_columns: Vec::new(),
            kept: Vec::new(),
            fixed: Vec::new(),
            deficiencies: Vec::new(),
            params: Vec::new(),
            near_unidentifiable: Vec::new(),
        });
    }
    let order: Vec<usize> = priority
        .iter()
        .copied()
        .chain((0..n).filter(|k| !seen[*k]))
        .collect();

    // 1. Scaling and zero columns.
    let column_norm: Vec<f64> = j.column_iter().map(|c| c.norm()).collect();
    let max_norm = column_norm.iter().copied().fold(0.0, f64::max);
    let zero: Vec<bool> = column_norm
        .iter()
        .map(|s| *s == 0.0 || *s <= opts.zero_column_tol * max_norm)
        .collect();
    let mut js = j.clone();
    for (k, mut col) in js.column_iter_mut().enumerate() {
        if zero[k] {
            col.fill(0.0);
        } else {
            col /= column_norm[k];
        }
    }

    // 2. Reduce to at most 2n rows (QR), or pad to n rows, and take the SVD.
    let b0 = if m > 2 * n {
        js.qr().r()
    } else if m < n {
        js.insert_rows(m, n - m, 0.0)
    } else {
        js
    };
    let dec = svd(&b0);
    let sv: Vec<f64> = dec.singular_values.iter().copied().collect();
    let vt = dec.v.transpose();
    let smax = sv.first().copied().unwrap_or(0.0);
    let threshold = opts.rank_tol * smax;
    let rank = sv.iter().filter(|s| **s > threshold).count();
    // B = Σ Vᵀ: n x n with BᵀB = J_sᵀ J_s.
    let mut b = DMatrix::zeros(n, n);
    for (i, s) in sv.iter().enumerate() {
        b.row_mut(i).copy_from(&(vt.row(i) * *s));
    }

    // 3. Null-space projector P = N Nᵀ.
    let p = if rank < n {
        let nt = vt.rows(rank, n - rank);
        nt.transpose() * nt
    } else {
        DMatrix::zeros(n, n)
    };

    // 4. Greedy selection of the columns to fix. A kept column can be fixed without
    //    losing rank iff some null vector of the kept columns has a non-zero component
    //    on it. Start from the orthonormal null space of all columns (from the SVD);
    //    fixing column c restricts it to the vectors with v_c = 0: a Householder
    //    reflection gathers row c's weight into one basis vector, which is dropped.
    //    One SVD in all, instead of one per candidate.
    let mut kept_set = vec![true; n];
    let mut kept_count = n;
    let mut fixed_order = Vec::new();
    let kept_list = |set: &[bool]| -> Vec<usize> { (0..n).filter(|k| set[*k]).collect() };
    let mut null: DMatrix<f64> = vt.rows(rank, n - rank).transpose();
    for &c in &order {
        if kept_count == rank || null.ncols() == 0 {
            break;
        }
        let w: DVector<f64> = null.row(c).transpose();
        let wn = w.norm();
        if !(zero[c] || wn > NULL_COMPONENT_TOL) {
            continue;
        }
        kept_set[c] = false;
        kept_count -= 1;
        fixed_order.push(c);
        let mut u = w;
        u[0] += if u[0] >= 0.0 { wn } else { -wn };
        let un = u.norm();
        if un > 0.0 {
            u /= un;
            let nu = &null * &u;
            null.ger(-2.0, &nu, &u, 1.0);
        }
        null = null.remove_column(0);
    }
    // Safeguard at the rank threshold: if the greedy pass left a dependent set, fix the
    // column with the largest share in the kept set's weakest direction.
    loop {
        let kept = kept_list(&kept_set);
        if kept.is_empty() || rank_of(&b, &kept, threshold) == kept.len() {
            break;
        }
        let dec = svd(&b.select_columns(&kept));
        let last = dec.v.column(kept.len() - 1);
        let mut worst = 0;
        for (i, &k) in kept.iter().enumerate() {
            let better = last[i].abs() > last[worst].abs() * (1.0 + 1e-12);
            let tie = (last[i].abs() - last[worst].abs()).abs() <= 1e-12 * last[worst].abs();
            let earlier =
                order.iter().position(|o| *o == k) < order.iter().position(|o| *o == kept[worst]);
            if better || (tie && earlier) {
                worst = i;
            }
        }
        kept_set[kept[worst]] = false;
        fixed_order.push(kept[worst]);
    }
    let kept = kept_list(&kept_set);
    let kept_svd = (!kept.is_empty()).then(|| svd(&b.select_columns(&kept)));

    // Relations of the fixed columns with the kept ones.
    let mut fixed = Vec::new();
    let mut deficiencies = Vec::new();
    for &f in &fixed_order {
        if zero[f] {
            fixed.push(FixedParam {
                index: f,
                name: names[f].clone(),
                reason: FixReason::ZeroColumn,
                in_span_of: Vec::new(),
                distance: 0.0,
                message: format!("{}: zero column, no effect on the measurements", names[f]),
            });
            deficiencies.push(Deficiency {
                fixed: f,
                components: vec![Component {
                    index: f,
                    name: names[f].clone(),
                    coefficient: 1.0,
                }],
            });
            continue;
        }
        let target = b.column(f).into_owned();
        let (c, distance) = match &kept_svd {
            Some(dec) => solve_with(dec, &b.select_columns(&kept), &target, threshold),
            None => (Vec::new(), target.norm()),
        };
        let in_span_of = significant(
            kept.iter().copied().zip(c.iter().copied()),
            names,
            opts.component_tol,
            true,
        );
        let message = format!("{}: in the span of {}", names[f], describe(&in_span_of));
        let mut v: Vec<(usize, f64)> = vec![(f, 1.0)];
        v.extend(kept.iter().copied().zip(c.iter().map(|x| -x)));
        let norm = v.iter().map(|x| x.1 * x.1).sum::<f64>().sqrt();
        let components = significant(
            v.into_iter().map(|(i, x)| (i, x / norm)),
            names,
            opts.component_tol,
            false,
        );
        deficiencies.push(Deficiency {
            fixed: f,
            components,
        });
        fixed.push(FixedParam {
            index: f,
            name: names[f].clone(),
            reason: FixReason::InSpan,
            in_span_of,
            distance,
            message,
        });
    }

    // 5. Conditioning of the kept set and inflation of each kept parameter.
    let mut inflation = vec![None; n];
    let mut condition_number = None;
    if let Some(dec) = &kept_svd {
        let svk: Vec<f64> = dec.singular_values.iter().copied().collect();
        let smin = svk.iter().copied().fold(f64::INFINITY, f64::min);
        let smaxk = svk.iter().copied().fold(0.0, f64::max);
        condition_number = Some(smaxk / smin);
        for (i, &k) in kept.iter().enumerate() {
            let var: f64 = (0..svk.len())
                .map(|r| (dec.v[(i, r)] / svk[r]).powi(2))
                .sum();
            inflation[k] = Some(var.sqrt());
        }
    }
    let mut near_unidentifiable = Vec::new();
    for &k in &kept {
        let Some(inf) = inflation[k] else { continue };
        if inf < opts.inflation_threshold {
            continue;
        }
        let others: Vec<usize> = kept.iter().copied().filter(|o| *o != k).collect();
        let (c, _) = least_squares(&b, &others, &b.column(k).into_owned(), threshold);
        near_unidentifiable.push(NearUnidentifiable {
            index: k,
            name: names[k].clone(),
            inflation: inf,
            correlated_with: significant(
                others.iter().copied().zip(c),
                names,
                opts.correlated_tol,
                false,
            ),
        });
    }
    near_unidentifiable.sort_by(|a, b| b.inflation.total_cmp(&a.inflation));

    let params = (0..n)
        .map(|k| {
            let share = p[(k, k)].clamp(0.0, 1.0);
            let confounded_with = if share >= opts.component_tol {
                (0..n)
                    .filter(|&q| q != k && p[(q, k)].abs() >= opts.component_tol)
                    .collect()
            } else {
                Vec::new()
            };
            ParamIdent {
                index: k,
                name: names[k].clone(),
                column_norm: column_norm[k],
                null_space_share: share,
                confounded_with,
                kept: kept_set[k],
                inflation: inflation[k],
            }
        })
        .collect();

    Ok(IdentReport {
        rows: m,
        columns: n,
        singular_values: sv,
        rank_tol: opts.rank_tol,
        rank,
        condition_number,
        zero_columns: (0..n).filter(|k| zero[*k]).collect(),
        kept,
        fixed,
        deficiencies,
        params,
        near_unidentifiable,
    })
}
