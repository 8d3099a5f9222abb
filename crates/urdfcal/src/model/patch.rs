//! Patch back: the joint origins a calibration changed, as edits of the URDF text
//! ([`crate::urdf::write::patch`] splices them into the user's file).
//!
//! A joint's corrected origin is [`Chain::origins`] of the estimate: `xyz = t_j`, the
//! rotation `R(rpy)·Exp(dphi)·Rot(axis, offset)` as rpy on the branch nearest the
//! nominal one. Only joints whose origin differs from nominal by more than `1e-12` (m or
//! rad) are edited, so an unchanged joint keeps its text byte for byte.

use super::chain::Chain;
use super::param_vector::Params;
use crate::urdf::write::OriginEdit;

/// Largest change (m, rad) of an origin still taken as "unchanged".
pub const UNCHANGED_TOLERANCE: f64 = 1e-12;

/// The edits that take the URDF from `nominal` to `params`: one per joint whose origin
/// changed.
pub fn origin_edits(chain: &Chain, nominal: &Params, params: &Params) -> Vec<OriginEdit> {
    let before = chain.origins(nominal.as_slice());
    chain
        .origins(params.as_slice())
        .into_iter()
        .zip(before)
        .filter(|((_, a), (_, b))| {
            (a.xyz - b.xyz).amax() > UNCHANGED_TOLERANCE
                || (a.rpy - b.rpy).amax() > UNCHANGED_TOLERANCE
        })
        .map(|((joint, origin), _)| OriginEdit { joint, origin })
        .collect()
}
