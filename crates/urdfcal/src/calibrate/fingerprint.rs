//! Fingerprints: which URDF, chain and tool point a report was made for, and which URDF
//! it wrote, so a report is not applied to another robot by mistake.
//!
//! A fingerprint is the 64-bit FNV-1a hash of a byte string, written `fnv1a64:` and 16
//! lower-case hex digits. FNV-1a (offset basis `0xcbf29ce484222325`, prime
//! `0x100000001b3`: `h ← (h ⊕ byte) · prime` per byte, wrapping) is stable across
//! platforms and versions; it detects accidental mix-ups, it is no protection against a
//! forged file. What is hashed:
//!
//! * a URDF: its text, byte for byte (a reformatted file is another file);
//! * a chain: its base link, tip link and movable joint names in chain order, each
//!   followed by a NUL byte;
//! * a tool point: its three coordinates as IEEE-754 little-endian bytes.

use crate::model::Chain;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The 64-bit FNV-1a hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// `fnv1a64:` and the hash of `bytes` in 16 hex digits.
pub fn fingerprint(bytes: &[u8]) -> String {
    format!("fnv1a64:{:016x}", fnv1a64(bytes))
}

/// The fingerprint of a chain: base, tip and movable joint names (module docs).
pub fn chain_fingerprint(chain: &Chain) -> String {
    let mut bytes = Vec::new();
    for s in [chain.base_link(), chain.tip_link()]
        .into_iter()
        .chain(chain.joint_names())
    {
        bytes.extend_from_slice(s.as_bytes());
        bytes.push(0);
    }
    fingerprint(&bytes)
}

/// The fingerprint of a tool point (module docs).
pub fn tool_fingerprint(tool: &Vector3<f64>) -> String {
    let bytes: Vec<u8> = tool.iter().flat_map(|v| v.to_le_bytes()).collect();
    fingerprint(&bytes)
}

/// What a report was made for and what it wrote.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fingerprints {
    /// The nominal URDF's text (the `--urdf` input).
    pub nominal_urdf: String,
    /// The chain (base, tip, movable joints).
    pub chain: String,
    /// The nominal tool point (`--tool`).
    pub tool: String,
    /// The calibrated URDF's text, when one was written.
    pub calibrated_urdf: Option<String>,
}

impl Fingerprints {
    /// The fingerprints of a calibration of `chain` in the URDF text `nominal_urdf` with
    /// the nominal tool point `tool`, which wrote `calibrated_urdf` (if it wrote one).
    pub fn new(
        nominal_urdf: &str,
        chain: &Chain,
        tool: &Vector3<f64>,
        calibrated_urdf: Option<&str>,
    ) -> Fingerprints {
        Fingerprints {
            nominal_urdf: fingerprint(nominal_urdf.as_bytes()),
            chain: chain_fingerprint(chain),
            tool: tool_fingerprint(tool),
            calibrated_urdf: calibrated_urdf.map(|t| fingerprint(t.as_bytes())),
        }
    }

    /// Whether the URDF text `urdf` is the nominal or the calibrated one of the report.
    pub fn matches_urdf(&self, urdf: &str) -> bool {
        let f = fingerprint(urdf.as_bytes());
        f == self.nominal_urdf || self.calibrated_urdf.as_deref() == Some(f.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // From the FNV reference (Fowler, Noll, Vo; draft-eastlake-fnv).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn chains_with_other_ends_or_joints_differ() {
        let a = Chain::baxter_left_arm();
        let u = crate::urdf::Urdf::baxter();
        let b = Chain::new(&u, "base", "left_wrist").unwrap();
        assert_ne!(chain_fingerprint(&a), chain_fingerprint(&b));
        assert_eq!(chain_fingerprint(&a), chain_fingerprint(&a.clone()));
        assert_ne!(
            tool_fingerprint(&Vector3::new(0.0, 0.0, 0.1)),
            tool_fingerprint(&Vector3::new(0.0, 0.0, 0.1 + 1e-12))
        );
    }
}
