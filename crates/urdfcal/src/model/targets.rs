//! Several targets (reflectors) on the tip link, each with its own tool point.
//!
//! A laser tracker often measures several reflectors at each pose. Target `k` is a
//! point `u_k` fixed in the tip link frame, so its world position is
//!
//! ```text
//! p_k(q; x) = world_from_tip(q; x) · u_k
//! ```
//!
//! with the same chain parameters for every target. A chain made with
//! [`Chain::with_targets`] knows the target names; its parameter vector
//! ([`super::layout`]) keeps target 0's tool point in the usual tool slots and appends
//! three slots per further target ([`super::Layout::extra_tool`]). Since
//! `p_k = p_0 + d`, `d = R_tip (u_k − u_0)` fixed to the tip frame, a small world
//! rotation `δθ` of the tip frame moves `p_k` by `∂p_0 + δθ × d`: the parameter
//! Jacobian of `p_k` is the tool point's plus `(∂θ/∂x) × d` column by column (the
//! orientation rows of [`Kinematics::pose_jacobian`]), with the three tool columns
//! (`R_tip`) moved to target `k`'s slots.
//!
//! ```
//! use nalgebra::Vector3;
//! use urdfcal::model::Chain;
//! let chain = Chain::baxter_left_arm().with_targets(&["A".into(), "B".into()]);
//! assert_eq!(chain.layout().len(), 7 * 7 + 9 + 3 + 8);
//! let tools = [Vector3::new(0.0, 0.0, 0.1), Vector3::new(0.05, 0.0, 0.1)];
//! let p = chain.nominal_params_targets(&tools);
//! assert_eq!(p.target_tool(1), tools[1]);
//! let kin = chain.kinematics(p.as_slice());
//! let q = [0.1; 7];
//! assert!((kin.target_position(&q, 0) - kin.tool_position(&q)).norm() < 1e-15);
//! let d = kin.target_position(&q, 1) - kin.target_position(&q, 0);
//! assert!((d.norm() - 0.05).abs() < 1e-12);
//! ```

use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, Vector3};
use std::cell::RefCell;

use super::chain::Chain;
use super::kinematics::Kinematics;
use super::param_vector::Params;

impl Chain {
    /// The same chain with the targets `names` (empty: the single tool point). The
    /// parameter vector grows by three slots per target beyond the first.
    pub fn with_targets(&self, names: &[String]) -> Chain {
        let mut c = self.clone();
        c.targets = names.to_vec();
        c
    }

    /// The target names (empty for the single tool point).
    pub fn targets(&self) -> &[String] {
        &self.targets
    }

    /// [`Chain::nominal_params`] with one tool point per target (`tools[k]` for target
    /// `k`; without targets, `tools[0]` is the tool point).
    ///
    /// # Panics
    /// If `tools` does not hold one point per target (one without targets).
    pub fn nominal_params_targets(&self, tools: &[Vector3<f64>]) -> Params {
        assert_eq!(
            tools.len(),
            self.targets.len().max(1),
            "one tool point per target"
        );
        let mut p = self.nominal_params(tools[0]);
        for (k, t) in tools.iter().enumerate().skip(1) {
            p.set_target_tool(k, t);
        }
        p
    }
}

impl Params {
    /// Target `k`'s tool point (tip frame, m); target 0's is [`Params::tool`].
    pub fn target_tool(&self, k: usize) -> Vector3<f64> {
        let i = self.layout().extra_tool(k);
        Vector3::new(self[i], self[i + 1], self[i + 2])
    }

    /// Sets target `k`'s tool point.
    pub fn set_target_tool(&mut self, k: usize, tool: &Vector3<f64>) {
        let i = self.layout().extra_tool(k);
        self.fixed_rows_mut::<3>(i).copy_from(tool);
    }
}

impl Kinematics {
    /// Target `k`'s point in the world frame; [`Kinematics::tool_position`] for
    /// `k = 0` or a chain without targets.
    #[inline]
    pub fn target_position(&self, q: &[f64], k: usize) -> Vector3<f64> {
        match self.targets_in_last.get(k) {
            Some(&v) if k > 0 => self.point_position(q, v),
            _ => self.tool_position(q),
        }
    }

    /// `∂p_k/∂x` (3 x n_params) into `jac` (resized if needed); returns `p_k`
    /// (computed as [`Kinematics::target_position`] does, bit for bit). For `k = 0`
    /// the tool point's Jacobian; else see [`Kinematics::target_pose_jacobian`].
    pub fn target_jacobian(&self, q: &[f64], k: usize, jac: &mut Matrix3xX<f64>) -> Vector3<f64> {
        if k == 0 {
            self.position_jacobian(q, jac);
            return self.target_position(q, k);
        }
        if jac.ncols() != self.n_params {
            *jac = Matrix3xX::zeros(self.n_params);
        }
        SCRATCH.with(|s| {
            let s = &mut *s.borrow_mut();
            let (p, _) = self.target_pose_jacobian(q, k, s);
            jac.copy_from(&s.fixed_rows::<3>(0));
            p
        })
    }
}

thread_local! {
    static SCRATCH: RefCell<Matrix6xX<f64>> = RefCell::new(Matrix6xX::zeros(0));
}

impl Kinematics {
    /// Rows 0..3: `∂p_k/∂x`; rows 3..6: the tip frame's orientation change, a small
    /// world rotation `δθ` with `R_tip <- Exp(δθ)·R_tip` (as
    /// [`Kinematics::pose_jacobian`]); 6 x n_params into `jac` (resized if needed).
    /// Returns `p_k` (as [`Kinematics::target_position`]) and `R_tip`.
    pub fn target_pose_jacobian(
        &self,
        q: &[f64],
        k: usize,
        jac: &mut Matrix6xX<f64>,
    ) -> (Vector3<f64>, Matrix3<f64>) {
        let tip = self.pose_jacobian(q, jac);
        let n = self.dof();
        let p = self.target_position(q, k);
        if k > 0 {
            // p_k = p_0 + d with d fixed to the tip frame: a world rotation δθ of the
            // tip frame moves p_k by ∂p_0 + δθ × d.
            let d = p - self.tool_position(q);
            for mut c in jac.column_iter_mut() {
                let w = Vector3::new(c[3], c[4], c[5]);
                let m = w.cross(&d);
                c[0] += m.x;
                c[1] += m.y;
                c[2] += m.z;
            }
            move_tool_columns(jac.as_mut_slice(), 6, 7 * n + 6, 7 * n + 9 + 3 * (k - 1));
        }
        (p, tip.rotation.to_rotation_matrix().into_inner())
    }
}

/// Moves the three tool columns (`rows` rows each, column-major `d`) from `from` to
/// `to`, leaving zeros at `from`.
pub(crate) fn move_tool_columns(d: &mut [f64], rows: usize, from: usize, to: usize) {
    for c in 0..3 {
        for r in 0..rows {
            d[(to + c) * rows + r] = d[(from + c) * rows + r];
            d[(from + c) * rows + r] = 0.0;
        }
    }
}
