//! One target per reader: the reader's public entry point on the input, then, for an
//! accepted input, invariants on what it returned and the code that consumes it.
//!
//! | target | entry point | then |
//! | --- | --- | --- |
//! | `urdf` | `Urdf::parse` | invariants; `patch` without edits and with the current origins give the text back byte for byte; a random edit re-parses to the edited origin; chains from each root to its leaves; FK equal to a naive FK |
//! | `poses` | `PoseSet::read`, `read_joints` | invariants (with targets: the rows of a pose agree, no target twice in one; orientations unit, `sigma_rot` in range); FK, per-target and orientation errors and the residual blocks are finite |
//! | `sweeps` | `SweepSet::read` (with and without the chain's names) | invariants; `fit_sweeps` |
//! | `corrections` | the `apply` paths: `Corrections` strictly, or the `origins` of a larger object | `edits`, `patch`, re-parse gives the corrected origins |
//! | `report` | `CalibrationReport` (BOM skipped, as `validate --report`) | JSON round trip; `frames_on` and FK; its `origins` through `apply` |
//!
//! A refusal must name the file it was given (`fuzz.urdf`, `fuzz.csv`).

use nalgebra::{Isometry3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdfcal::calibrate::report::CalibrationReport;
use urdfcal::data::{DataError, PoseSet, SweepSet, MAX_PLAUSIBLE_COORDINATE_M};
use urdfcal::model::{Chain, Motion};
use urdfcal::report::PoseErrors;
use urdfcal::urdf::write::KEEP_TOLERANCE;
use urdfcal::urdf::{patch, Corrections, Origin, OriginEdit, Urdf, UrdfError};

use super::common::naive_tip;
use super::engine::{fnv, Checked, Target, Verdict};

/// Whether the library readers refuse values beyond the plausibility limits below.
/// They do not: the command line applies the limits after reading
/// (`crates/urdfcal-cli/src/checks.rs`, tested by `cli_catalogue`), so here an
/// accepted value beyond a limit is counted and shown as "absurd accepted", not a
/// failure. Set it to `true` if the limits move into the readers.
pub const LIMITS_ENFORCED: bool = false;
/// Largest plausible joint origin or tool coordinate (m).
pub const LIMIT_ORIGIN_M: f64 = 100.0;
/// Largest plausible joint value (rad, or m) and rpy angle (rad).
pub const LIMIT_JOINT_RAD: f64 = 1e4;
/// Largest plausible noise or σ (m).
pub const LIMIT_SIGMA_M: f64 = 1.0;

const URDF_FILE: &str = "fuzz.urdf";
const CSV_FILE: &str = "fuzz.csv";

fn absurd(what: String) -> Checked {
    if LIMITS_ENFORCED {
        Err(format!("absurd value accepted: {what}"))
    } else {
        Ok(Verdict::Absurd(what))
    }
}

fn rng_for(input: &[u8]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(fnv(input))
}

/// A refusal's message must name the file.
fn refused(e: impl std::fmt::Display, file: &str) -> Checked {
    let m = e.to_string();
    if !m.starts_with(file) {
        return Err(format!("error message does not name the file: {m}"));
    }
    Ok(Verdict::Rejected)
}

/// Lines of `input`, counting `\n` and `\r` each (an upper bound for any reader).
fn max_line(input: &[u8]) -> usize {
    1 + input.iter().filter(|&&b| b == b'\n' || b == b'\r').count()
}

/// A URDF refusal: names the file, at a line and column inside the text.
fn urdf_refused(e: UrdfError, input: &[u8]) -> Checked {
    let pos = match &e {
        UrdfError::Xml { line, col, .. } | UrdfError::Invalid { line, col, .. } => {
            Some((*line as usize, *col))
        }
        _ => None,
    };
    if let Some((line, col)) = pos {
        if line == 0 || col == 0 || line > max_line(input) {
            return Err(format!("error position {line}:{col} outside the text: {e}"));
        }
    }
    refused(e, URDF_FILE)
}

/// A CSV refusal: names the file, at a line inside the text.
fn csv_refused(e: DataError, input: &[u8]) -> Checked {
    if let DataError::BadCell { line, .. } = &e {
        if *line == 0 || *line > max_line(input) {
            return Err(format!("error line {line} outside the text: {e}"));
        }
    }
    refused(e, CSV_FILE)
}

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn iso_finite(t: &Isometry3<f64>) -> bool {
    finite3(&t.translation.vector) && t.rotation.coords.iter().all(|x| x.is_finite())
}

/// A number with at most `decimals` decimals in `[-max, max]`, exactly as
/// `format_number` writes it back (so a patched file re-reads it bit for bit).
pub fn decimal(rng: &mut ChaCha8Rng, max: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    let k = rng.random_range(-(max * scale) as i64..=(max * scale) as i64);
    format!("{:.*}", decimals as usize, k as f64 / scale)
        .parse()
        .unwrap()
}

/// A random origin of decimal-exact numbers.
pub fn decimal_origin(rng: &mut ChaCha8Rng) -> Origin {
    let d = rng.random_range(0..=9);
    Origin {
        xyz: Vector3::from_fn(|_, _| decimal(rng, 2.0, d)),
        rpy: Vector3::from_fn(|_, _| decimal(rng, 3.2, d)),
    }
}

// ---------------------------------------------------------------------------- URDF

pub const URDF: Target = Target {
    name: "urdf",
    check: check_urdf,
    generate: Some(|rng| super::gen_urdf::random_urdf(rng).text.into_bytes()),
    dictionary: &[
        "<link name=\"x\"/>",
        "<link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>",
        "<joint name=\"jx\" type=\"revolute\"><parent link=\"base\"/><child link=\"x\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\"/></joint>",
        "<joint name=\"jy\" type=\"fixed\"><parent link=\"x\"/><child link=\"base\"/></joint>",
        "<joint name=\"jz\" type=\"prismatic\"/>",
        "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>",
        "<origin/>",
        "<axis xyz=\"0 0 0\"/>",
        "<axis xyz=\"1e308 1e308 1e308\"/>",
        "<limit lower=\"1\" upper=\"-1\"/>",
        "<mimic joint=\"left_s0\" multiplier=\"1e308\"/>",
        "<parent link=\"base\"/>",
        "<child link=\"base\"/>",
        " type=\"floating\"",
        " type=\"planar\"",
        " type=\"continuous\"",
        " xyz=\"1 2 3\"",
        " rpy=\"1 2\"",
        "<!-- -->",
        "<![CDATA[<joint>]]>",
        "<?pi x?>",
        "<!DOCTYPE robot [<!ENTITY e \"1 2 3\">]>",
        "&e;",
        "&#x20;",
        "&#10;",
        "&amp;",
        "&lt;",
        "<xacro:property name=\"a\" value=\"1\"/>",
        "${pi/2}",
        " xmlns=\"urn:x\"",
        " xmlns:xacro=\"http://www.ros.org/wiki/xacro\"",
        "</joint>",
        "</link>",
        "</robot>",
        "<robot name=\"r\">",
        "\t",
        "\r\n",
    ],
};

fn check_urdf(input: &[u8]) -> Checked {
    let Ok(text) = std::str::from_utf8(input) else {
        return Ok(Verdict::Rejected); // read_to_string refuses it before the parser
    };
    let u = match Urdf::parse(text, URDF_FILE) {
        Ok(u) => u,
        Err(e) => return urdf_refused(e, input),
    };
    urdf_invariants(&u, text)?;
    let mut rng = rng_for(input);
    patch_invariants(&u, text, &mut rng)?;
    let mut verdict = chains(&u, &mut rng)?;
    let beyond = |l: &urdfcal::urdf::Limit| l.lower.abs().max(l.upper.abs()) > LIMIT_JOINT_RAD;
    if let Some(j) = u.joints.iter().find(|j| {
        j.origin.xyz.amax() > LIMIT_ORIGIN_M
            || j.origin.rpy.amax() > LIMIT_JOINT_RAD
            || j.limit.as_ref().is_some_and(beyond)
    }) {
        verdict = absurd(format!(
            "urdf: joint '{}' origin xyz {:?} rpy {:?} limit {:?}",
            j.name,
            j.origin.xyz.as_slice(),
            j.origin.rpy.as_slice(),
            j.limit.map(|l| (l.lower, l.upper))
        ))?;
    }
    Ok(verdict)
}

/// What `Urdf::parse` promises about an accepted file.
fn urdf_invariants(u: &Urdf, text: &str) -> Result<(), String> {
    if u.source() != text {
        return Err("source() is not the text".into());
    }
    if u.links.is_empty() {
        return Err("accepted without links".into());
    }
    let in_text = |r: std::ops::Range<usize>| {
        r.start <= r.end
            && r.end <= text.len()
            && text.is_char_boundary(r.start)
            && text.is_char_boundary(r.end)
    };
    for (i, l) in u.links.iter().enumerate() {
        if u.links[..i].iter().any(|m| m.name == l.name) {
            return Err(format!("duplicate link '{}' accepted", l.name));
        }
        if !in_text(l.loc.bytes()) || l.loc.line() == 0 {
            return Err(format!("link '{}': bad location {:?}", l.name, l.loc));
        }
        if let Some(inr) = &l.inertial {
            let ok = inr.mass.is_finite()
                && inr.mass >= 0.0
                && inr.inertia.iter().all(|x| x.is_finite())
                && finite3(&inr.origin.xyz)
                && finite3(&inr.origin.rpy);
            if !ok {
                return Err(format!("link '{}': inertial {inr:?}", l.name));
            }
        }
    }
    for (i, j) in u.joints.iter().enumerate() {
        let name = &j.name;
        if u.joints[..i].iter().any(|k| k.name == *name) {
            return Err(format!("duplicate joint '{name}' accepted"));
        }
        if u.link(&j.parent).is_none() || u.link(&j.child).is_none() {
            return Err(format!("joint '{name}': parent or child link missing"));
        }
        if u.joints[..i].iter().any(|k| k.child == j.child) {
            return Err(format!("link '{}' is the child of two joints", j.child));
        }
        if !finite3(&j.origin.xyz) || !finite3(&j.origin.rpy) {
            return Err(format!("joint '{name}': origin {:?}", j.origin));
        }
        let n = j.axis.norm();
        if !n.is_finite() || (n - 1.0).abs() > 1e-12 {
            return Err(format!(
                "joint '{name}': axis {:?} is not a unit vector",
                j.axis
            ));
        }
        if let Some(l) = &j.limit {
            let finite = [l.lower, l.upper, l.effort, l.velocity]
                .iter()
                .all(|x| x.is_finite());
            if !finite {
                return Err(format!("joint '{name}': limit {l:?}"));
            }
        }
        if let Some((lo, hi)) = j.bounds() {
            if lo > hi {
                return Err(format!("joint '{name}': bounds {lo} > {hi}"));
            }
        }
        if let Some(m) = &j.mimic {
            if !(m.multiplier.is_finite() && m.offset.is_finite()) || u.joint(&m.joint).is_none() {
                return Err(format!("joint '{name}': mimic {m:?}"));
            }
        }
        let ol = &j.origin_loc;
        let ranges = [ol.element(), ol.xyz_value(), ol.rpy_value()];
        let offsets = [ol.after_tag_name(), ol.first_child()];
        let bad = ranges.into_iter().flatten().any(|r| !in_text(r))
            || offsets.into_iter().flatten().any(|o| !in_text(o..o))
            || !in_text(j.loc.bytes());
        if bad {
            return Err(format!("joint '{name}': positions out of the text {ol:?}"));
        }
    }
    Ok(())
}

/// Byte-for-byte identity of no-op patches, and a random edit that re-reads as asked.
fn patch_invariants(u: &Urdf, text: &str, rng: &mut ChaCha8Rng) -> Result<(), String> {
    match patch(u, &[]) {
        Ok(t) if t == text => {}
        Ok(_) => return Err("patch without edits changed the text".into()),
        Err(e) => return Err(format!("patch without edits failed: {e}")),
    }
    let current: Vec<OriginEdit> = u
        .joints
        .iter()
        .map(|j| OriginEdit {
            joint: j.name.clone(),
            origin: j.origin,
        })
        .collect();
    match patch(u, &current) {
        Ok(t) if t == text => {}
        Ok(_) => return Err("patch with the current origins changed the text".into()),
        Err(e) => return Err(format!("patch with the current origins failed: {e}")),
    }
    if u.joints.is_empty() {
        return Ok(());
    }
    let mut edits: Vec<OriginEdit> = Vec::new();
    for _ in 0..rng.random_range(1..=3) {
        let j = &u.joints[rng.random_range(0..u.joints.len())];
        if edits.iter().any(|e| e.joint == j.name) {
            continue;
        }
        let mut origin = decimal_origin(rng);
        // Sometimes keep a part, or some components, as they are.
        if rng.random_bool(0.2) {
            origin.rpy = j.origin.rpy;
        }
        if rng.random_bool(0.2) {
            origin.xyz = j.origin.xyz;
        }
        for k in 0..3 {
            if rng.random_bool(0.2) {
                origin.xyz[k] = j.origin.xyz[k];
            }
        }
        edits.push(OriginEdit {
            joint: j.name.clone(),
            origin,
        });
    }
    let out = patch(u, &edits).map_err(|e| format!("patch {edits:?} failed: {e}"))?;
    let re = Urdf::parse(&out, "patched.urdf")
        .map_err(|e| format!("patched text does not re-read: {e}\nedits {edits:?}"))?;
    same_except_origins(u, &re, &edits)
}

/// `re` has the links and joints of `u`, with the origins of `edits` (to
/// [`KEEP_TOLERANCE`]) and every other origin unchanged.
pub fn same_except_origins(u: &Urdf, re: &Urdf, edits: &[OriginEdit]) -> Result<(), String> {
    let names = |u: &Urdf| u.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>();
    if names(u) != names(re) || u.links.len() != re.links.len() {
        return Err(format!(
            "patched file has other joints or links: {:?} vs {:?}",
            names(u),
            names(re)
        ));
    }
    for (a, b) in u.joints.iter().zip(&re.joints) {
        if (a.kind, &a.parent, &a.child, a.axis, a.limit, &a.mimic)
            != (b.kind, &b.parent, &b.child, b.axis, b.limit, &b.mimic)
        {
            return Err(format!("joint '{}' changed beyond its origin", a.name));
        }
        let want = edits
            .iter()
            .find(|e| e.joint == a.name)
            .map_or(a.origin, |e| e.origin);
        let dx = (b.origin.xyz - want.xyz).amax();
        let dr = (b.origin.rpy - want.rpy).amax();
        // The written decimals round by at most KEEP_TOLERANCE; the difference of two
        // f64 near `v` carries a few ulps of `v` on top (1.570796327 - 1.5707963265 is
        // 5e-10 + 3e-16: `regression_rounding_at_the_ninth_decimal`).
        let tol =
            |v: &nalgebra::Vector3<f64>| KEEP_TOLERANCE + 8.0 * f64::EPSILON * v.amax().max(1.0);
        if !(dx <= tol(&want.xyz) && dr <= tol(&want.rpy)) {
            return Err(format!(
                "joint '{}': re-read origin {:?}, expected {:?}",
                a.name, b.origin, want
            ));
        }
    }
    Ok(())
}

/// Chains from up to 2 roots to up to 3 of their leaves; FK of each against the naive
/// FK of `tests/common` (which shares no code with `Chain`).
fn chains(u: &Urdf, rng: &mut ChaCha8Rng) -> Checked {
    let mut verdict = Verdict::Accepted;
    for root in u.root_links().into_iter().take(2) {
        for tip in u.leaves_below(root).into_iter().take(3) {
            let chain = match Chain::new(u, root, &tip) {
                Ok(c) => c,
                Err(e) => {
                    refused(e, URDF_FILE)?;
                    continue;
                }
            };
            if let Verdict::Absurd(a) = fk_matches_naive(u, &chain, rng)? {
                verdict = Verdict::Absurd(a);
            }
        }
    }
    Ok(verdict)
}

/// Joint vectors: zero, random, the bounds, and one beyond them.
fn joint_vectors(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let n = chain.dof();
    let mut qs = vec![vec![0.0; n]];
    qs.push(
        chain
            .joints()
            .iter()
            .map(|j| match j.motion {
                Motion::Revolute => rng.random_range(-3.2..3.2),
                Motion::Prismatic => rng.random_range(-1.0..1.0),
            })
            .collect(),
    );
    let bound = |j: &urdfcal::model::ChainJoint, hi: bool| {
        j.limit
            .filter(|_| !j.continuous)
            .map_or(0.0, |l| if hi { l.upper } else { l.lower })
    };
    qs.push(chain.joints().iter().map(|j| bound(j, false)).collect());
    qs.push(chain.joints().iter().map(|j| bound(j, true)).collect());
    qs.push(vec![LIMIT_JOINT_RAD; n]);
    qs
}

fn fk_matches_naive(u: &Urdf, chain: &Chain, rng: &mut ChaCha8Rng) -> Checked {
    let tool = Vector3::new(0.01, -0.02, 0.1);
    let params = chain.nominal_params(tool);
    let kin = chain.kinematics(params.as_slice());
    // Every translation on the path, for the tolerance and the plausibility of FK.
    let reach: f64 = 1.0 + tool.norm() + u.joints.iter().map(|j| j.origin.xyz.norm()).sum::<f64>();
    let plausible = u
        .joints
        .iter()
        .all(|j| j.origin.xyz.amax() <= LIMIT_ORIGIN_M);
    for q in joint_vectors(chain, rng) {
        let prismatic_travel: f64 = chain
            .joints()
            .iter()
            .zip(&q)
            .filter(|(j, _)| j.motion == Motion::Prismatic)
            .map(|(_, v)| v.abs())
            .sum();
        let t = kin.world_from_tip(&q);
        if !plausible || q.iter().any(|v| v.abs() > LIMIT_JOINT_RAD) {
            // Sums of translations near f64::MAX overflow, in any order of products.
            if !iso_finite(&t) {
                return absurd(format!("urdf: FK not finite, q = {q:?}"));
            }
            continue;
        }
        if !iso_finite(&t) {
            return Err(format!(
                "FK not finite for plausible origins, q = {q:?}: {t:?}"
            ));
        }
        let naive = naive_tip(
            u,
            chain.base_link(),
            chain.tip_link(),
            &q,
            params.as_slice(),
        );
        let scale = reach + prismatic_travel;
        let dt = (t.translation.vector - naive.translation.vector).norm();
        let dr = t.rotation.angle_to(&naive.rotation);
        if !(dt <= 1e-9 * scale && dr <= 1e-9 * (1.0 + q.len() as f64)) {
            return Err(format!(
                "chain {} -> {}: FK differs from the naive FK by {dt:e} m, {dr:e} rad at q = {q:?}",
                chain.base_link(),
                chain.tip_link()
            ));
        }
    }
    Ok(Verdict::Accepted)
}

// --------------------------------------------------------------------------- poses

const CSV_DICTIONARY: &[&str] = &[
    ",",
    "\n",
    "\r\n",
    "\r",
    "\"",
    "\"a,b\"",
    "\"\"\"",
    "# comment\n",
    ",,,,",
    "x",
    "y",
    "z",
    "sigma",
    "x_true",
    "y_true",
    "z_true",
    ",sigma",
    ",x_true,y_true,z_true",
    "joint",
    "target",
    ",target",
    ",target,pose",
    "pose",
    ",qx,qy,qz,qw,sigma_rot",
    "qx",
    "qw",
    "sigma_rot",
    "0.7071067811865476",
    "left_s0",
    "left_w2",
    "left_e1",
    "NaN",
    "1e308",
    "-0",
    " ",
    "\t",
];

pub const POSES: Target = Target {
    name: "poses",
    check: check_poses,
    generate: None,
    dictionary: CSV_DICTIONARY,
};

fn baxter() -> &'static (Urdf, Chain) {
    static B: std::sync::OnceLock<(Urdf, Chain)> = std::sync::OnceLock::new();
    B.get_or_init(|| (Urdf::baxter(), Chain::baxter_left_arm()))
}

fn check_poses(input: &[u8]) -> Checked {
    let chain = &baxter().1;
    let names = chain.joint_names();
    let read_joints = PoseSet::read_joints(input, CSV_FILE, &names);
    let p = match PoseSet::read(input, CSV_FILE, &names) {
        Ok(p) => p,
        Err(e) => {
            if let Err(e) = &read_joints {
                csv_refused(e.clone(), input)?;
            }
            return csv_refused(e, input);
        }
    };
    let n = p.len();
    let dof = names.len();
    let bad = |what: &str| Err(format!("poses: {what}"));
    if n == 0 || p.dof() != dof || p.q().len() != n * dof || p.lines().len() != n {
        return bad("sizes");
    }
    if p.measured().len() != n {
        return bad("measured count");
    }
    if p.lines().windows(2).any(|w| w[0] >= w[1]) || p.lines()[0] < 2 {
        return bad("lines not increasing from 2");
    }
    if !p.q().iter().all(|x| x.is_finite()) {
        return bad("joint value not finite");
    }
    let in_metres = |v: &Vector3<f64>| finite3(v) && v.amax() <= MAX_PLAUSIBLE_COORDINATE_M;
    if !p.measured().iter().all(in_metres) {
        return bad("measured position not finite or beyond the metres limit");
    }
    if let Some(t) = p.truth() {
        if t.len() != n || !t.iter().all(in_metres) {
            return bad("truth");
        }
    }
    if let Some(s) = p.sigma() {
        if s.len() != n || !s.iter().all(|&s| (0.0..=0.1).contains(&s)) {
            // 0 is noise-free (weighted with the 1 µm floor).
            return bad("sigma not in [0, 0.1] m");
        }
    }
    // Positions are optional for read_joints: it accepts what read accepts.
    match read_joints {
        Ok(j) if j.q() == p.q() && j.len() == n => {}
        Ok(_) => return bad("read_joints gives other joint values than read"),
        Err(e) => return bad(&format!("read accepts but read_joints refuses: {e}")),
    }
    // What validate does with them.
    let kin = chain.kinematics(chain.nominal_params(Vector3::zeros()).as_slice());
    let sum = PoseErrors::of(&kin, &p).summary();
    let s = sum.vs_measured;
    if s.n != n
        || ![s.mean_m, s.max_m, s.std_m, s.rms_m]
            .iter()
            .all(|x| x.is_finite())
    {
        return bad(&format!("error statistics {s:?}"));
    }
    extra_invariants(&p, chain)?;
    if let Some(q) = p.q().iter().find(|q| q.abs() > LIMIT_JOINT_RAD) {
        return absurd(format!("poses: joint value {q:e}"));
    }
    Ok(Verdict::Accepted)
}

/// Targets and orientations (issue 10): the reader's rules, and what `calibrate`
/// evaluates on them (per-target errors, orientation errors, residual blocks).
fn extra_invariants(p: &PoseSet, chain: &Chain) -> Result<(), String> {
    let n = p.len();
    let bad = |what: String| Err(format!("poses: {what}"));
    let t = p.targets().len();
    if t > 0 {
        let mut seen: Vec<(usize, usize)> = Vec::new();
        for i in 0..n {
            let (k, pose) = (p.target_of(i), p.pose_of(i));
            if k >= t || pose >= p.n_poses() {
                return bad(format!("row {i}: target {k} or pose {pose} out of range"));
            }
            if seen.contains(&(pose, k)) {
                return bad(format!("row {i}: target {k} twice at pose {pose}"));
            }
            seen.push((pose, k));
            let first = (0..i).find(|&r| p.pose_of(r) == pose).unwrap_or(i);
            let d = p
                .joints(i)
                .iter()
                .zip(p.joints(first))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if d > 1e-9 {
                return bad(format!("row {i}: joints differ by {d:e} from its pose's"));
            }
        }
    } else if p.n_poses() != n {
        return bad("poses without targets".into());
    }
    if let Some(o) = p.orientations() {
        if o.len() != n {
            return bad("orientation count".into());
        }
        for (i, q) in o.iter().enumerate() {
            let s = p.sigma_rot_of(i).unwrap_or(f64::NAN);
            if (q.into_inner().norm() - 1.0).abs() > 1e-12 || !(1e-6..=0.5).contains(&s) {
                return bad(format!("row {i}: orientation {q:?} or sigma_rot {s}"));
            }
        }
    }
    if t == 0 && p.orientations().is_none() {
        return Ok(());
    }
    let tchain = chain.with_targets(p.targets());
    let tools = vec![Vector3::new(0.0, 0.0, 0.1); t.max(1)];
    let params = tchain.nominal_params_targets(&tools);
    let kin = tchain.kinematics(params.as_slice());
    let errs = PoseErrors::of(&kin, p);
    for ts in urdfcal::report::per_target(p, &errs) {
        if !ts.summary.vs_measured.mean_m.is_finite() && ts.rows > 0 {
            return bad(format!("target {}: {:?}", ts.target, ts.summary));
        }
    }
    if let Some(e) = urdfcal::report::orientation_errors(&kin, p) {
        if !e
            .iter()
            .all(|x| x.is_finite() && *x <= std::f64::consts::PI + 1e-12)
        {
            return bad("orientation error not in [0, π]".into());
        }
    }
    let kept: Vec<usize> = (0..params.len()).collect();
    let info = urdfcal::report::Information::of_points(&tchain, &params, &kept, p, 1e-3);
    if !info.matrix().iter().all(|x| x.is_finite()) {
        return bad("information not finite".into());
    }
    Ok(())
}

// -------------------------------------------------------------------------- sweeps

pub const SWEEPS: Target = Target {
    name: "sweeps",
    check: check_sweeps,
    generate: None,
    dictionary: CSV_DICTIONARY,
};

fn sweep_invariants(s: &SweepSet) -> Result<(), String> {
    let dof = s.dof();
    if s.sweeps.is_empty() || dof != s.joint_names.len() {
        return Err("sweeps: empty or dof".into());
    }
    for w in &s.sweeps {
        let n = w.len();
        let Some(jidx) = s.joint_names.iter().position(|j| *j == w.joint) else {
            return Err(format!("sweeps: joint '{}' not a column", w.joint));
        };
        // Groups of fewer than 3 points are read; the axis stage skips them (a warning).
        let sizes = n >= 1 && w.q.len() == n * dof && w.angles.len() == n && w.lines.len() == n;
        if !sizes {
            return Err(format!("sweeps: sizes of the sweep of '{}'", w.joint));
        }
        let finite = w.q.iter().all(|x| x.is_finite())
            && w.points
                .iter()
                .all(|p| finite3(&p.coords) && p.coords.amax() <= MAX_PLAUSIBLE_COORDINATE_M);
        if !finite {
            return Err(format!("sweeps: values of the sweep of '{}'", w.joint));
        }
        for i in 0..n {
            if w.angles[i] != w.joints(i, dof)[jidx] {
                return Err(format!("sweeps: angle {i} of '{}'", w.joint));
            }
        }
    }
    Ok(())
}

fn check_sweeps(input: &[u8]) -> Checked {
    let chain = &baxter().1;
    let names = chain.joint_names();
    // Without names every other column is a joint.
    if let Ok(s) = SweepSet::read(input, CSV_FILE, None) {
        sweep_invariants(&s)?;
    }
    let s = match SweepSet::read(input, CSV_FILE, Some(&names)) {
        Ok(s) => s,
        Err(e) => return csv_refused(e, input),
    };
    sweep_invariants(&s)?;
    // What `axes` and the axis method do with them: an error is fine, a panic is not.
    let _ = urdfcal::axis::sweeps::fit_sweeps(chain, &s, &Default::default());
    for w in &s.sweeps {
        if let Some(q) = w.q.iter().find(|q| q.abs() > LIMIT_JOINT_RAD) {
            return absurd(format!("sweeps: joint value {q:e}"));
        }
    }
    Ok(Verdict::Accepted)
}

// ----------------------------------------------------------------------- corrections

const JSON_DICTIONARY: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "null",
    "true",
    "\"origins\"",
    "\"origins\": {}",
    "\"xyz\": [0, 0, 0]",
    "\"rpy\": [1e308, 0, 0]",
    "\"xyz\": [0, 0]",
    "\"left_s0\"",
    "\"left_e1\": {}",
    "\"nonexistent\": {}",
    "\"tool\": [0, 0, 0]",
    "\"base_frame\": {\"xyz\": [0, 0, 0], \"rotation_vector\": [1e308, 1e308, 1e308]}",
    "\"base\": \"base\"",
    "\"tip\": \"left_hand_link\"",
    "\\u0000",
    "\\ud800",
    "\\\"",
    "1e400",
    "-0",
    "\u{feff}",
];

pub const CORRECTIONS: Target = Target {
    name: "corrections",
    check: check_corrections,
    generate: None,
    dictionary: JSON_DICTIONARY,
};

/// The two ways `urdfcal apply` reads a corrections file: the `origins` of an object
/// with other keys too (a report, a truth.json), else strictly as [`Corrections`].
fn corrections_like_apply(text: &str) -> Option<Corrections> {
    let v: Option<serde_json::Value> = serde_json::from_str(text).ok();
    if let Some(obj) = v.as_ref().and_then(|v| v.as_object()) {
        if let (Some(origins), true) = (obj.get("origins"), obj.len() > 1) {
            return serde_json::from_value(serde_json::json!({ "origins": origins })).ok();
        }
    }
    serde_json::from_str(text).ok()
}

/// Applies `c` to `u` as `apply` does; the patched text must re-read with the
/// corrected origins.
fn apply_corrections(u: &Urdf, c: &Corrections) -> Checked {
    let edits = match c.edits(u) {
        Ok(e) => e,
        Err(e) => return refused(e, u.file_name.as_str()),
    };
    let out = patch(u, &edits).map_err(|e| format!("patch failed after edits(): {e}"))?;
    let re = Urdf::parse(&out, "patched.urdf")
        .map_err(|e| format!("patched text does not re-read: {e}"))?;
    same_except_origins(u, &re, &edits)?;
    if let Some(e) = edits
        .iter()
        .find(|e| e.origin.xyz.amax() > LIMIT_ORIGIN_M || e.origin.rpy.amax() > LIMIT_JOINT_RAD)
    {
        return absurd(format!("corrections: '{}' {:?}", e.joint, e.origin));
    }
    Ok(Verdict::Accepted)
}

fn check_corrections(input: &[u8]) -> Checked {
    let Ok(text) = std::str::from_utf8(input) else {
        return Ok(Verdict::Rejected);
    };
    match corrections_like_apply(text) {
        None => Ok(Verdict::Rejected),
        Some(c) => {
            // A JSON round trip of what was read is the same corrections.
            let back: Corrections = serde_json::from_str(&serde_json::to_string(&c).unwrap())
                .map_err(|e| format!("corrections do not round-trip: {e}"))?;
            if back != c {
                return Err("corrections round trip differs".into());
            }
            apply_corrections(&baxter().0, &c)
        }
    }
}

// --------------------------------------------------------------------------- report

pub const REPORT: Target = Target {
    name: "report",
    check: check_report,
    generate: None,
    dictionary: JSON_DICTIONARY,
};

fn check_report(input: &[u8]) -> Checked {
    let Ok(text) = std::str::from_utf8(input) else {
        return Ok(Verdict::Rejected);
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Ok(r) = serde_json::from_str::<CalibrationReport>(text) else {
        return Ok(Verdict::Rejected);
    };
    let json = serde_json::to_string(&r).map_err(|e| format!("report does not serialise: {e}"))?;
    let back: CalibrationReport =
        serde_json::from_str(&json).map_err(|e| format!("report does not round-trip: {e}"))?;
    if back != r {
        return Err("report round trip differs (a non-finite number?)".into());
    }
    let (u, chain) = baxter();
    let mut verdict = Verdict::Accepted;
    // `validate --report` on the chain the report names.
    if (r.base.as_str(), r.tip.as_str()) == (chain.base_link(), chain.tip_link()) {
        let p = r.frames_on(chain);
        let kin = chain.kinematics(p.as_slice());
        let t = kin.tool_position(&vec![0.5; chain.dof()]);
        let base_ok = r.base_frame.as_ref().is_none_or(|b| {
            b.xyz.iter().all(|x| x.abs() <= LIMIT_ORIGIN_M)
                && b.rotation_vector.iter().all(|x| x.abs() <= LIMIT_JOINT_RAD)
        });
        let plausible = base_ok && r.tool.iter().all(|x| x.abs() <= LIMIT_ORIGIN_M);
        if !finite3(&t) && plausible {
            return Err(format!("FK of a plausible report not finite: {t:?}"));
        }
        if !plausible {
            verdict = absurd(format!(
                "report: tool {:?}, base frame {:?}",
                r.tool, r.base_frame
            ))?;
        }
    }
    if !r.sigma_m.is_finite() || r.sigma_m > LIMIT_SIGMA_M {
        verdict = absurd(format!("report: sigma_m {}", r.sigma_m))?;
    }
    // `apply --corrections report.json`.
    let c = Corrections {
        origins: r.origins.clone(),
    };
    if let Verdict::Absurd(a) = apply_corrections(u, &c)? {
        verdict = Verdict::Absurd(a);
    }
    Ok(verdict)
}

// --------------------------------------------------------------------------- compliance

/// `compliance.json` (`fk --compliance`, `validate --compliance`): what
/// `ComplianceFile::apply` accepts on the chain it names gives a finite compliant tool
/// point.
pub const COMPLIANCE: Target = Target {
    name: "compliance",
    check: check_compliance,
    generate: None,
    dictionary: JSON_DICTIONARY,
};

fn check_compliance(input: &[u8]) -> Checked {
    use urdfcal::calibrate::compliance::ComplianceFile;
    use urdfcal::model::ComplianceModel;
    let Ok(text) = std::str::from_utf8(input) else {
        return Ok(Verdict::Rejected);
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Ok(c) = serde_json::from_str::<ComplianceFile>(text) else {
        return Ok(Verdict::Rejected);
    };
    let json = serde_json::to_string(&c).map_err(|e| format!("does not serialise: {e}"))?;
    let back: ComplianceFile =
        serde_json::from_str(&json).map_err(|e| format!("does not round-trip: {e}"))?;
    if back != c {
        return Err("compliance round trip differs (a non-finite number?)".into());
    }
    let (u, chain) = baxter();
    let mut p = chain.nominal_params(Vector3::new(0.0, 0.0, 0.1));
    if c.apply(chain, &mut p).is_err() {
        return Ok(Verdict::Rejected);
    }
    let m = ComplianceModel::new(u, chain, c.gravity_vector(), c.payload_point())
        .map_err(|e| format!("apply accepted what the model refuses: {e}"))?;
    let kin = chain.kinematics(p.as_slice());
    let t = m.tool_position(&kin, p.as_slice(), &vec![0.5; chain.dof()]);
    if !finite3(&t) {
        return Err(format!(
            "compliant FK of an accepted file not finite: {t:?}"
        ));
    }
    Ok(Verdict::Accepted)
}
