//! The order in which parameters the data do not identify are fixed at nominal.
//!
//! An unidentifiable parameter lies in the span of others; which of them to fix is a
//! choice, and this order makes it: predictions do not depend on it, but the URDF
//! written afterwards does (a tracker offset belongs in the base frame, not in the
//! first joint's origin).

use super::scheme::paper_scheme;
use crate::model::{Chain, Layout};

/// The order in which candidates are fixed when they are not identifiable (earliest
/// first; full-vector indices, a subset of `candidates`):
///
/// 1. the paper's along-axis origin coordinates ([`paper_scheme`]`.fixed`): each joint
///    origin slides along its own axis without changing any point;
/// 2. the orientation error about each joint's own axis: the component `k` of `dphi_j`
///    with the largest `|a_j[k]|` (`a_j` the axis in the joint frame; `dphi.z` for
///    Baxter). A rotation of joint `j`'s frame about its axis commutes with the motion,
///    so it equals a joint offset, and the next frame (or the tool) can undo it;
/// 3. the joint offsets, in joint order;
/// 4. when the base frame is a candidate: the first joint's other origin and
///    orientation parameters, in index order. The base frame and the first joint's
///    frame act through their product only; the measurement (tracker) frame belongs in
///    the base estimate, not in the URDF's first joint;
/// 5. the remaining orientation errors, in index order (a tilt that only the solution
///    shows to be unidentifiable, such as the last joint's with the tool point on its
///    axis, is fixed rather than the translations that absorb it);
/// 6. when the base frame is a candidate: every other candidate but the base in index
///    order, then the base frame, rotation before translation (`rx, ry, rz, x, y, z`).
///    With the first joint's frame fixed, a turn about its axis and a shift along it
///    are still exact symmetries (for any size) between the base frame and the second
///    joint's frame; fixing the second joint's parameters keeps the whole tracker frame
///    in the base estimate and out of the URDF (fixing `base.z`, `base.rz` instead
///    would write the tracker's height and heading into the second joint's origin).
///    Rotation before translation: trading a base translation for a rotation holds
///    only to first order and breaks down for a tracker far from the base;
///
/// then every other candidate in index order (the analysis appends them; see
/// [`fix_order`] for the whole list).
pub fn fix_priority(chain: &Chain, candidates: &[usize]) -> Vec<usize> {
    let layout: Layout = chain.layout();
    let is_candidate = |i: &usize| candidates.contains(i);
    let mut order: Vec<usize> = paper_scheme(chain).fixed;
    for (j, cj) in chain.joints.iter().enumerate() {
        let a = cj.axis.into_inner();
        let k = (0..3)
            .max_by(|&u, &v| a[u].abs().total_cmp(&a[v].abs()).then(v.cmp(&u)))
            .unwrap_or(2);
        order.push(layout.dphi(j) + k);
    }
    order.extend((0..chain.dof()).map(|j| layout.offset(j)));
    let base: Vec<usize> = (layout.base_rot()..layout.base_rot() + 3)
        .chain(layout.base_xyz()..layout.base_xyz() + 3)
        .collect();
    let with_base = base.iter().any(is_candidate);
    if chain.dof() > 0 && with_base {
        order.extend(layout.origin_xyz(0)..layout.origin_xyz(0) + 3);
        order.extend(layout.dphi(0)..layout.dphi(0) + 3);
    }
    order.extend((0..chain.dof()).flat_map(|j| layout.dphi(j)..layout.dphi(j) + 3));
    if with_base {
        order.extend(candidates.iter().copied().filter(|i| !base.contains(i)));
        order.extend(base);
    }
    let mut out = Vec::new();
    for i in order {
        if is_candidate(&i) && !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

/// [`fix_priority`] followed by the other candidates in index order.
pub fn fix_order(chain: &Chain, candidates: &[usize]) -> Vec<usize> {
    let mut order = fix_priority(chain, candidates);
    for &c in candidates {
        if !order.contains(&c) {
            order.push(c);
        }
    }
    order
}
