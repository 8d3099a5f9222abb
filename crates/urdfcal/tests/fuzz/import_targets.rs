//! The readers of `urdfcal import`: the CDR decoder on raw payloads (`cdr`), and the
//! joint-state and tracker readers with the window search after them (`import`).
//!
//! | target | entry point | then |
//! | --- | --- | --- |
//! | `cdr` | `decode_joint_state` | re-encoding the decoded message and decoding it again gives the same bytes |
//! | `import` | `JointStates::read_mcap` (MCAP magic), `read_csv` (`%time` header), else `TrackerSamples::read` | times sorted and finite, sizes; `import` against a fixed tracker or fixed joint states: poses within the windows, finite σ ≥ 0 |
//!
//! A refusal of a file must name it (`fuzz.mcap`, `fuzz.csv`).

use nalgebra::Vector3;
use urdfcal::data::import::cdr::{decode_joint_state, encode_joint_state};
use urdfcal::data::import::{import, ImportError, JointStates, TrackerSamples};
use urdfcal::data::LengthUnit;

use super::engine::{Checked, Target, Verdict};

const MCAP_FILE: &str = "fuzz.mcap";
const CSV_FILE: &str = "fuzz.csv";

pub const CDR: Target = Target {
    name: "cdr",
    check: check_cdr,
    generate: None,
    dictionary: &[
        "\0\0\0\0",
        "\x01\0\0\0",
        "\x07\0\0\0",
        "\x7f\x7f\x7f\x7f",
        "\0\x01\0\0",
        "left_s0\0",
    ],
};

fn check_cdr(input: &[u8]) -> Checked {
    let m = match decode_joint_state(input) {
        Ok(m) => m,
        Err(e) if e.is_empty() => return Err("an empty error message".into()),
        Err(_) => return Ok(Verdict::Rejected),
    };
    let bytes = encode_joint_state(&m);
    let again =
        decode_joint_state(&bytes).map_err(|e| format!("re-encoded message refused: {e}"))?;
    if encode_joint_state(&again) != bytes {
        return Err("decode(encode(m)) differs from m".into());
    }
    if m.nanosec >= 1_000_000_000 {
        return Err("nanosec of 1e9 or more accepted".into());
    }
    Ok(Verdict::Accepted)
}

pub const IMPORT: Target = Target {
    name: "import",
    check: check_import,
    generate: None,
    dictionary: &[
        "%time,",
        "field.header.stamp",
        "field.name0",
        "field.position0",
        ",left_s0",
        ",left_w2",
        "time,x,y,z\n",
        "Time [s],X [mm],Y [mm],Z [mm]\n",
        "1766361600000000000",
        "1766361600.5",
        "sensor_msgs/msg/JointState",
        "nan",
        "1e308",
        ",",
        "\n",
    ],
};

const CHAIN: [&str; 7] = [
    "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
];

fn refused(e: ImportError, file: &str) -> Checked {
    let m = e.to_string();
    if !m.starts_with(file) {
        return Err(format!("error message does not name the file: {m}"));
    }
    Ok(Verdict::Rejected)
}

fn states_invariants(js: &JointStates) -> Result<(), String> {
    if js.t.is_empty() || js.q.len() != js.t.len() * CHAIN.len() {
        return Err("joint states: sizes".into());
    }
    if js.t.windows(2).any(|w| w[0] > w[1]) || !js.t.iter().all(|t| t.is_finite()) {
        return Err("joint states: times not sorted or not finite".into());
    }
    if js.messages < js.len() + js.skipped {
        return Err("joint states: message counts".into());
    }
    Ok(())
}

/// `import` of `js` and `tracker`: refused as unusable, or poses inside the windows.
fn import_invariants(js: &JointStates, tracker: &TrackerSamples) -> Checked {
    let imp = match import(js, tracker, &Default::default()) {
        Ok(i) => i,
        Err(ImportError::Unusable { reasons, .. }) if !reasons.is_empty() => {
            return Ok(Verdict::Accepted)
        }
        Err(e) => return Err(format!("import failed other than unusable: {e}")),
    };
    let n = imp.poses.len();
    if n == 0 || n > imp.windows.len() || imp.poses.q().len() != n * CHAIN.len() {
        return Err("import: pose count".into());
    }
    for w in &imp.windows {
        if !(w.start <= w.end && w.end - w.start >= 1.0) {
            return Err(format!("import: window {} to {}", w.start, w.end));
        }
    }
    let sigma = imp.poses.sigma().ok_or("import: no sigma")?;
    if sigma.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err("import: sigma not finite and >= 0".into());
    }
    Ok(Verdict::Accepted)
}

/// Still joint states for 5 s at 10 Hz (one window), and tracker samples inside it.
fn fixed_states() -> JointStates {
    let t: Vec<f64> = (0..50).map(|k| 1766361600.0 + k as f64 * 0.1).collect();
    JointStates {
        file: "fixed".into(),
        joint_names: CHAIN.iter().map(|s| s.to_string()).collect(),
        q: vec![0.1; t.len() * CHAIN.len()],
        messages: t.len(),
        t,
        skipped: 0,
        receive_times: false,
        topic: None,
    }
}

fn fixed_tracker(js: &JointStates) -> TrackerSamples {
    let (a, b) = (js.t[0], js.t[js.len() - 1]);
    let t: Vec<f64> = (0..40).map(|k| a + (b - a) * k as f64 / 40.0).collect();
    TrackerSamples {
        file: "fixed".into(),
        p: t.iter()
            .map(|&x| Vector3::new(0.5, 0.1, (x - a) * 1e-4))
            .collect(),
        lines: (2..t.len() + 2).collect(),
        t,
        ignored_columns: vec![],
    }
}

fn check_import(input: &[u8]) -> Checked {
    if input.starts_with(mcap::MAGIC) {
        let js = match JointStates::read_mcap(input, MCAP_FILE, &CHAIN, &Default::default(), None) {
            Ok(js) => js,
            Err(e) => return refused(e, MCAP_FILE),
        };
        states_invariants(&js)?;
        let tracker = fixed_tracker(&js);
        return import_invariants(&js, &tracker);
    }
    if input.starts_with(b"%time") {
        let js = match JointStates::read_csv(input.to_vec(), CSV_FILE, &CHAIN, &Default::default())
        {
            Ok(js) => js,
            Err(e) => return refused(e, CSV_FILE),
        };
        states_invariants(&js)?;
        let tracker = fixed_tracker(&js);
        return import_invariants(&js, &tracker);
    }
    let unit = if input.windows(2).any(|w| w == b"mm") {
        LengthUnit::Mm
    } else {
        LengthUnit::M
    };
    let tr = match TrackerSamples::read(input, CSV_FILE, unit) {
        Ok(t) => t,
        Err(e) => return refused(e, CSV_FILE),
    };
    if tr.t.is_empty() || tr.p.len() != tr.t.len() || tr.lines.len() != tr.t.len() {
        return Err("tracker: sizes".into());
    }
    if tr.t.windows(2).any(|w| w[0] > w[1]) || !tr.t.iter().all(|t| t.is_finite()) {
        return Err("tracker: times not sorted or not finite".into());
    }
    if tr
        .p
        .iter()
        .any(|p| !p.iter().all(|v| v.is_finite() && v.abs() <= 20.0))
    {
        return Err("tracker: a point beyond 20 m or not finite".into());
    }
    // The tracker's own clock: shift the fixed joint states onto it.
    let mut js = fixed_states();
    let shift = tr.t[0] - js.t[0];
    js.t.iter_mut().for_each(|t| *t += shift);
    import_invariants(&js, &tr)
}
