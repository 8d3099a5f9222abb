//! The CLI's plausibility limits on a URDF (`urdfcal-cli/src/checks.rs::urdf`), with
//! the same messages: a joint origin coordinate beyond 100 m or an origin angle beyond
//! 1e4 rad is refused (`UrdfError`).

use crate::errors::LibError;
use urdfcal::show::fmt_num;
use urdfcal::urdf::Urdf;

/// Largest plausible coordinate of a URDF origin, m (the CLI's `MAX_COORD_M`).
const MAX_COORD_M: f64 = 100.0;
/// Largest plausible angle, rad (the CLI's `MAX_JOINT_VALUE`).
const MAX_ANGLE: f64 = 1e4;

/// Refuses implausible joint origins.
pub fn urdf(urdf: &Urdf) -> Result<(), LibError> {
    for j in &urdf.joints {
        if let Some(v) = j.origin.xyz.iter().find(|v| v.abs() > MAX_COORD_M) {
            return Err(LibError::Other(
                "UrdfError",
                format!(
                    "{}:{}:{}: joint '{}': origin coordinate {} m is beyond the plausibility \
                     limit of {} m",
                    urdf.file_name,
                    j.loc.line(),
                    j.loc.col(),
                    j.name,
                    fmt_num(*v),
                    fmt_num(MAX_COORD_M)
                ),
                Some("URDF origins are in metres: fix the <origin xyz=...> of that joint".into()),
            ));
        }
        if let Some(v) = j.origin.rpy.iter().find(|v| v.abs() > MAX_ANGLE) {
            return Err(LibError::Other(
                "UrdfError",
                format!(
                    "{}:{}:{}: joint '{}': origin angle {} rad is beyond the plausibility \
                     limit of {} rad",
                    urdf.file_name,
                    j.loc.line(),
                    j.loc.col(),
                    j.name,
                    fmt_num(*v),
                    fmt_num(MAX_ANGLE)
                ),
                Some(
                    "URDF rpy angles are in radians: fix the <origin rpy=...> of that joint".into(),
                ),
            ));
        }
    }
    Ok(())
}
