//! The full parameter vector of a chain, typed: its [`Layout`] and its values.
//!
//! Code outside `model` and `params` reads and writes parameters through the accessors
//! ([`Params::tool`], [`Params::world_from_base`], [`Params::origin`], [`Params::dphi`],
//! [`Params::offset`]) or by the slot indices of the [`crate::params::Registry`]; it
//! never computes a slot from the layout itself. A `Params` dereferences to its values
//! (a `DVector<f64>`), so the linear algebra of the estimators reads it directly.
//!
//! ```
//! use nalgebra::Vector3;
//! use urdfcal::model::Chain;
//! let chain = Chain::baxter_left_arm();
//! let mut p = chain.nominal_params(Vector3::new(0.0, 0.0, 0.1));
//! assert_eq!(p.tool(), Vector3::new(0.0, 0.0, 0.1));
//! p.set_base(&Vector3::new(0.5, 0.0, 0.0), &Vector3::zeros());
//! assert_eq!(p.world_from_base().translation.vector.x, 0.5);
//! assert_eq!(p.origin(0), chain.joints()[0].origin.xyz);
//! ```

use super::layout::Layout;
use nalgebra::{DVector, Isometry3, Vector3};
use std::ops::{Deref, DerefMut};

/// A chain's full parameter vector (SI units: metres, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    layout: Layout,
    values: DVector<f64>,
}

/// A parameter vector whose length does not fit its layout.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("a parameter vector of {got} values for a chain of {n_joints} movable joints (which needs {expected})")]
#[non_exhaustive]
pub struct ParamsLengthError {
    /// Movable joints of the chain.
    pub n_joints: usize,
    /// The length the layout needs.
    pub expected: usize,
    /// The length given.
    pub got: usize,
}

impl Params {
    /// All zeros (no origins, no tool: not a robot, a start for building one).
    pub fn zeros(layout: Layout) -> Params {
        Params {
            layout,
            values: DVector::zeros(layout.len()),
        }
    }

    /// Values in the layout's slot order; errors when the length does not fit.
    pub fn new(layout: Layout, values: DVector<f64>) -> Result<Params, ParamsLengthError> {
        if values.len() != layout.len() {
            return Err(ParamsLengthError {
                n_joints: layout.n_joints,
                expected: layout.len(),
                got: values.len(),
            });
        }
        Ok(Params { layout, values })
    }

    /// The layout.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The values, in slot order.
    pub fn values(&self) -> &DVector<f64> {
        &self.values
    }

    /// The values, by value.
    pub fn into_values(self) -> DVector<f64> {
        self.values
    }

    /// The same layout with other values (of the same length).
    pub fn with_values(&self, values: DVector<f64>) -> Result<Params, ParamsLengthError> {
        Params::new(self.layout, values)
    }

    fn v3(&self, i: usize) -> Vector3<f64> {
        Vector3::new(self.values[i], self.values[i + 1], self.values[i + 2])
    }

    fn set3(&mut self, i: usize, v: &Vector3<f64>) {
        self.values.fixed_rows_mut::<3>(i).copy_from(v);
    }

    /// The tool point in the tip frame (m).
    pub fn tool(&self) -> Vector3<f64> {
        self.v3(self.layout.tool())
    }

    /// Sets the tool point.
    pub fn set_tool(&mut self, tool: &Vector3<f64>) {
        self.set3(self.layout.tool(), tool)
    }

    /// The base translation `b` (m).
    pub fn base_xyz(&self) -> Vector3<f64> {
        self.v3(self.layout.base_xyz())
    }

    /// The base rotation vector `br` (rad).
    pub fn base_rotation_vector(&self) -> Vector3<f64> {
        self.v3(self.layout.base_rot())
    }

    /// `world_from_base = Trans(b)·Exp(br)`.
    pub fn world_from_base(&self) -> Isometry3<f64> {
        Isometry3::new(self.base_xyz(), self.base_rotation_vector())
    }

    /// Sets the base translation and rotation vector.
    pub fn set_base(&mut self, xyz: &Vector3<f64>, rotation_vector: &Vector3<f64>) {
        self.set3(self.layout.base_xyz(), xyz);
        self.set3(self.layout.base_rot(), rotation_vector);
    }

    /// Origin translation `t_j` of movable joint `j` (m).
    pub fn origin(&self, j: usize) -> Vector3<f64> {
        self.v3(self.layout.origin_xyz(j))
    }

    /// Sets the origin translation of joint `j`.
    pub fn set_origin(&mut self, j: usize, t: &Vector3<f64>) {
        self.set3(self.layout.origin_xyz(j), t)
    }

    /// Orientation error `dphi_j` of joint `j` (rad).
    pub fn dphi(&self, j: usize) -> Vector3<f64> {
        self.v3(self.layout.dphi(j))
    }

    /// Sets the orientation error of joint `j`.
    pub fn set_dphi(&mut self, j: usize, dphi: &Vector3<f64>) {
        self.set3(self.layout.dphi(j), dphi)
    }

    /// Joint offset of joint `j` (rad, or m for a prismatic joint).
    pub fn offset(&self, j: usize) -> f64 {
        self.values[self.layout.offset(j)]
    }

    /// The values at the slots `slots` (in that order).
    pub fn select(&self, slots: &[usize]) -> DVector<f64> {
        DVector::from_iterator(slots.len(), slots.iter().map(|&i| self.values[i]))
    }

    /// A copy with `x[k]` written into slot `slots[k]`.
    ///
    /// # Panics
    /// If `x` and `slots` differ in length or a slot is out of range.
    pub fn with_selected(&self, slots: &[usize], x: &[f64]) -> Params {
        assert_eq!(slots.len(), x.len(), "one value per slot");
        let mut p = self.clone();
        for (k, &i) in slots.iter().enumerate() {
            p.values[i] = x[k];
        }
        p
    }
}

impl Deref for Params {
    type Target = DVector<f64>;
    fn deref(&self) -> &DVector<f64> {
        &self.values
    }
}

impl DerefMut for Params {
    fn deref_mut(&mut self) -> &mut DVector<f64> {
        &mut self.values
    }
}

impl std::ops::Sub for &Params {
    type Output = DVector<f64>;
    /// The difference of the values (same layout expected).
    fn sub(self, other: &Params) -> DVector<f64> {
        &self.values - &other.values
    }
}
