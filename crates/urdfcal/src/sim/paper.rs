//! The paper's numbers: Table 3 (nominal and "actual" position parameters of the
//! simulation, millimetres as printed) and Table 1 (the axis-method rpy of the real
//! robot, radians as printed).
//!
//! Rows 1..7 are the origins of Baxter's left-arm joints s0, s1, e0, e1, w0, w1, w2;
//! row 1 is the fixed `left_torso_arm_mount` joint composed with the `left_s0` origin
//! (expressed in the `torso` frame), row 8 the tool point in the `left_wrist` frame.

/// The joints of Table 3's rows 1..7.
pub const JOINTS: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

/// The tip link of the paper's chain.
pub const TIP: &str = "left_wrist";

/// The paper's nominal tool point (its P8, Table 3 row 8) in the [`TIP`] frame,
/// metres.
pub fn tool_m() -> nalgebra::Vector3<f64> {
    let [x, y, z] = TABLE3_NOMINAL_MM[7];
    nalgebra::Vector3::new(x, y, z) * 1e-3
}

/// The paper's set-up as command-line options: `--tip left_wrist --tool X,Y,Z`.
pub fn chain_flags() -> String {
    let t = tool_m();
    let f = crate::urdf::write::format_number;
    format!("--tip {TIP} --tool {},{},{}", f(t.x), f(t.y), f(t.z))
}

/// The fixed joint that row 1 composes with `left_s0`.
pub const MOUNT_JOINT: &str = "left_torso_arm_mount";

/// Table 3, nominal, millimetres: rows 1..8, (x, y, z).
pub const TABLE3_NOMINAL_MM: [[f64; 3]; 8] = [
    [64.0, 256.0, 129.6],
    [72.0, 0.0, 272.0],
    [102.0, 4.0, 3.0],
    [66.0, 0.0, 265.0],
    [103.6, 4.0, 5.0],
    [14.0, 0.0, 273.0],
    [116.0, -2.0, 3.0],
    [3.0, 4.0, 162.0],
];

/// Table 3, actual, millimetres: rows 1..8, (x, y, z).
pub const TABLE3_ACTUAL_MM: [[f64; 3]; 8] = [
    [64.03, 259.0, 129.6],
    [69.00, 0.0, 270.4],
    [102.0, 0.0, 0.0],
    [69.00, 0.0, 262.4],
    [103.6, 0.0, 0.0],
    [10.00, 0.0, 270.7],
    [116.0, 0.0, 0.0],
    [0.0, 0.0, 158.6],
];

/// The coordinate Table 3 marks "×" (not identified) in rows 1..7: 0 = x, 1 = y, 2 = z.
pub const TABLE3_FIXED_AXIS: [usize; 7] = [2, 1, 0, 1, 0, 1, 0];

/// Table 1, the axis method's rpy (radians, as printed) for rows 1..7. Row 1 is the
/// composed `left_torso_arm_mount` · `left_s0` orientation in the `torso` frame.
pub const TABLE1_RPY: [[f64; 3]; 7] = [
    [0.002, 0.012, 0.785],
    [-1.570, 0.000, 0.016],
    [1.570, 0.000, 1.580],
    [0.000, -1.572, -1.570],
    [1.580, 0.000, 1.590],
    [0.000, -1.579, -1.567],
    [1.572, 0.000, 1.561],
];

/// Table 1, the measured joint axis directions (in the base frame, x normalised > 0 by
/// the paper) for rows 1..7.
pub const TABLE1_AXES: [[f64; 3]; 7] = [
    [-0.007, 0.009, 1.000],
    [0.712, -0.702, 0.013],
    [0.702, 0.712, -0.011],
    [0.712, -0.703, 0.014],
    [0.697, 0.717, -0.030],
    [0.712, -0.702, 0.017],
    [0.701, 0.713, -0.021],
];

/// The paper's Table 4 (simulation, mm): mean, max, std of the position error before
/// calibration.
pub const TABLE4_BEFORE_MM: [f64; 3] = [11.8318, 23.2101, 4.3979];
/// The paper's Table 4 (simulation, mm): mean, max, std after calibration.
pub const TABLE4_AFTER_MM: [f64; 3] = [2.4912, 4.9249, 1.0486];
