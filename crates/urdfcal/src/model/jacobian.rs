//! Analytic Jacobians of the tool point and tip frame.
//!
//! Let `p` be the tool point in the world, and for joint `j` (notation of
//! [`super::kinematics`]):
//!
//! - `R_pre,j` the world rotation of the frame in which `t_j` acts
//!   (`F_{j-1} · prev_from_parent_j`),
//! - `R_j = R_pre,j · R(rpy_j) · Exp(dphi_j)` the world rotation of the joint frame
//!   before its motion, and `o_j` its origin,
//! - `z_j = R_j · a_j` the world joint axis, `ℓ_j = p − o_j` the lever arm.
//!
//! A small world rotation `δθ` about `o_j` of everything after it moves `p` by
//! `δθ × ℓ_j`. Since `Exp(dphi + δ) = Exp(dphi) · Exp(Jr(dphi) δ)`, a change `δ` of
//! `dphi_j` is the world rotation `δθ = R_j · Jr(dphi_j) · δ`. Hence, per block of
//! columns of `∂p/∂x` (and of the orientation rows `∂θ/∂x`, where the tip rotation
//! changes as `R_tip <- Exp(δθ) · R_tip`):
//!
//! ```text
//! t_j        ∂p = R_pre,j                                 ∂θ = 0
//! dphi_j     ∂p = (R_j Jr(dphi_j) e_k) × ℓ_j  (k = x,y,z)  ∂θ = R_j Jr(dphi_j)
//! offset_j   ∂p = z_j × ℓ_j (revolute), z_j (prismatic)    ∂θ = z_j (revolute), 0
//! base b     ∂p = I                                        ∂θ = 0
//! base br    ∂p = (Jl(br) e_k) × (p − b)                   ∂θ = Jl(br)
//! tool       ∂p = R_tip                                    ∂θ = 0
//! ```
//!
//! (`Trans(b)·Exp(br + δ) = Trans(b)·Exp(Jl(br) δ)·Exp(br)`.) The joint-angle columns
//! equal the offset columns. None of the position columns of `t_j` and the tool depend
//! on translations: with the rotations fixed, the tool point is affine in the origin
//! translations and the tool point (the paper's `X = K p + d`).
//!
//! The Jacobian is filled in two sweeps without scratch memory: the first, base to
//! tip, writes the final `t_j` columns (`R_pre,j`) and parks `o_j` in the offset column;
//! the second, once `p` is known, turns them into the remaining columns.

use nalgebra::{Isometry3, Matrix3, Matrix3xX, Matrix6xX, Vector3};

use super::kinematics::{rotate_and_move, to_isometry, Kinematics};

#[inline(always)]
fn put<const ROWS: usize>(d: &mut [f64], col: usize, row: usize, v: &Vector3<f64>) {
    let i = col * ROWS + row;
    d[i] = v.x;
    d[i + 1] = v.y;
    d[i + 2] = v.z;
}

#[inline(always)]
fn get<const ROWS: usize>(d: &[f64], col: usize, row: usize) -> Vector3<f64> {
    let i = col * ROWS + row;
    Vector3::new(d[i], d[i + 1], d[i + 2])
}

impl Kinematics {
    /// d(tool position)/d(full parameter vector), 3 x n_params, into `jac` (resized if
    /// needed); returns the tool position.
    pub fn position_jacobian(&self, q: &[f64], jac: &mut Matrix3xX<f64>) -> Vector3<f64> {
        if jac.ncols() != self.n_params {
            *jac = Matrix3xX::zeros(self.n_params);
        }
        let (_, p) = self.fill::<3>(q, jac.as_mut_slice());
        p
    }

    /// Rows 0..3: d(tool position); rows 3..6: d(orientation of the tip frame), a small
    /// world rotation `δθ` with `R <- Exp(δθ)·R`; w.r.t. the full parameter vector,
    /// 6 x n_params, into `jac` (resized if needed). Returns `world_from_tip` (the
    /// tool point is `world_from_tip * tool`).
    pub fn pose_jacobian(&self, q: &[f64], jac: &mut Matrix6xX<f64>) -> Isometry3<f64> {
        if jac.ncols() != self.n_params {
            *jac = Matrix6xX::zeros(self.n_params);
        }
        let (r_tip, p_tip) = self.fill::<6>(q, jac.as_mut_slice());
        to_isometry(&r_tip, &p_tip)
    }

    /// Geometric Jacobian w.r.t. the joint angles, 6 x dof (resized if needed): rows
    /// 0..3 the tool point's velocity, rows 3..6 the tip frame's angular velocity (world).
    pub fn joint_jacobian(&self, q: &[f64], jac: &mut Matrix6xX<f64>) {
        let n = self.fk.len();
        assert_eq!(q.len(), n, "joint vector length");
        if jac.ncols() != n {
            *jac = Matrix6xX::zeros(n);
        }
        let d = jac.as_mut_slice();
        let mut r = Matrix3::<f64>::identity();
        let mut p = Vector3::<f64>::zeros();
        for (i, (j, &qj)) in self.fk.iter().zip(q).enumerate() {
            p += r * j.trans;
            // Origin, then the axis (z of the turned frame, unchanged by the motion).
            put::<6>(d, i, 0, &p);
            rotate_and_move(&mut r, &mut p, j, qj);
            put::<6>(d, i, 3, &r.column(2).into_owned());
        }
        let tool = p + r * self.tool_in_last;
        for (i, j) in self.fk.iter().enumerate() {
            let z = get::<6>(d, i, 3);
            if j.prismatic {
                put::<6>(d, i, 0, &z);
                put::<6>(d, i, 3, &Vector3::zeros());
            } else {
                let lever = tool - get::<6>(d, i, 0);
                put::<6>(d, i, 0, &z.cross(&lever));
            }
        }
    }

    /// Fills the parameter Jacobian (`ROWS` = 3: position only; 6: with orientation)
    /// into column-major `d`; returns the tip frame's rotation and the tool point.
    /// (For `ROWS` = 6 the second value is the tip origin.)
    fn fill<const ROWS: usize>(&self, q: &[f64], d: &mut [f64]) -> (Matrix3<f64>, Vector3<f64>) {
        let n = self.fk.len();
        assert_eq!(q.len(), n, "joint vector length");
        assert_eq!(d.len(), ROWS * self.n_params);
        let zero = Vector3::<f64>::zeros();
        // Slots of further targets' tool points (super::targets): not this point's.
        d[ROWS * (7 * n + 9)..].fill(0.0);
        // Sweep 1: base to tip.
        let mut r = Matrix3::<f64>::identity();
        let mut p = Vector3::<f64>::zeros();
        for (i, ((j, c), &qj)) in self.fk.iter().zip(&self.jac).zip(q).enumerate() {
            let col = 7 * i;
            let pre = r * c.pre_rot;
            for k in 0..3 {
                put::<ROWS>(d, col + k, 0, &pre.column(k).into_owned());
            }
            p += r * j.trans;
            put::<ROWS>(d, col + 6, 0, &p);
            rotate_and_move(&mut r, &mut p, j, qj);
        }
        let tool = p + r * self.tool_in_last;
        let r_tip = r * self.tip_rot;
        // Sweep 2: lever arms.
        for (i, (j, c)) in self.fk.iter().zip(&self.jac).enumerate() {
            let col = 7 * i;
            let pre = Matrix3::from_columns(&[
                get::<ROWS>(d, col, 0),
                get::<ROWS>(d, col + 1, 0),
                get::<ROWS>(d, col + 2, 0),
            ]);
            let lever = tool - get::<ROWS>(d, col + 6, 0);
            let w = pre * c.dphi_rot;
            let z = pre * c.axis_pre;
            for k in 0..3 {
                let wk = w.column(k).into_owned();
                put::<ROWS>(d, col + 3 + k, 0, &wk.cross(&lever));
                if ROWS == 6 {
                    put::<ROWS>(d, col + k, 3, &zero);
                    put::<ROWS>(d, col + 3 + k, 3, &wk);
                }
            }
            if j.prismatic {
                put::<ROWS>(d, col + 6, 0, &z);
                if ROWS == 6 {
                    put::<ROWS>(d, col + 6, 3, &zero);
                }
            } else {
                put::<ROWS>(d, col + 6, 0, &z.cross(&lever));
                if ROWS == 6 {
                    put::<ROWS>(d, col + 6, 3, &z);
                }
            }
        }
        // Base frame and tool point.
        let base = 7 * n;
        let from_base = tool - self.base_trans;
        for k in 0..3 {
            let e = Vector3::ith(k, 1.0);
            let jl = self.base_jl.column(k).into_owned();
            put::<ROWS>(d, base + k, 0, &e);
            put::<ROWS>(d, base + 3 + k, 0, &jl.cross(&from_base));
            put::<ROWS>(d, base + 6 + k, 0, &r_tip.column(k).into_owned());
            if ROWS == 6 {
                put::<ROWS>(d, base + k, 3, &zero);
                put::<ROWS>(d, base + 3 + k, 3, &jl);
                put::<ROWS>(d, base + 6 + k, 3, &zero);
            }
        }
        // The non-geometric slots (compliances, payload mass) do not move the chain.
        d[ROWS * (base + 9)..].fill(0.0);
        if ROWS == 6 {
            (r_tip, p + r * self.tip_trans)
        } else {
            (r_tip, tool)
        }
    }
}
