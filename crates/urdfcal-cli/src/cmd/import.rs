//! `urdfcal import`: a recorded campaign (ROS joint states and tracker samples) as a
//! poses file, one pose per stationary window (rules: `urdfcal::data::import`).

use crate::common::{write_or_stdout, CliError, CliResult, Files, RobotArgs};
use crate::input::data_error;
use std::path::PathBuf;
use urdfcal::data::import::{
    fmt_seconds, import, ImportError, ImportOptions, Imported, JointStates, TrackerSamples,
};
use urdfcal::data::{write_poses, Coupling, LengthUnit, ReadOptions};
use urdfcal::show::fmt_num;

/// Most groups of outside samples listed.
const MAX_GROUPS: usize = 8;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint states: a ROS 2 bag folder (metadata.yaml + .mcap), an .mcap file, or the
    /// CSV of `rostopic echo -p /robot/joint_states`.
    #[arg(long, value_name = "JS")]
    joint_states: PathBuf,
    /// The bag's topic of sensor_msgs/msg/JointState. Default: the only such topic.
    #[arg(long, value_name = "TOPIC")]
    topic: Option<String>,
    /// Tracker samples: CSV with a time column (seconds) and x,y,z.
    #[arg(long, value_name = "T.csv")]
    tracker: PathBuf,
    /// Unit of the tracker's coordinates: m or mm (the output is in metres).
    #[arg(long, value_name = "UNIT", default_value = "m")]
    units: String,
    /// Shortest stationary window, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0)]
    dwell: f64,
    /// A joint is still below this speed, rad/s (m/s for prismatic joints).
    #[arg(long, value_name = "RAD_S", default_value_t = 0.01)]
    max_joint_speed: f64,
    /// Seconds added to the tracker's times to put them on the joint states' clock.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    time_offset: f64,
    /// URDF joint names from the recorded joint names, urdf-joint=recorded-name: e.g.
    /// `left_s0=arm_joint_1,left_s1=arm_joint_2`. Unmapped joints are looked up under
    /// their own names.
    #[arg(long, value_name = "JOINT=NAME,...")]
    joint_map: Option<String>,
    /// A URDF joint's value as a sum or difference of recorded joints, e.g.
    /// `joint_3=j3+j2`; repeat for several.
    #[arg(long, value_name = "JOINT=NAME+NAME", allow_hyphen_values = true)]
    couple: Vec<String>,
    /// The poses file to write (the format `calibrate --poses` reads, with sigma).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

fn options(a: &Args) -> CliResult<ReadOptions> {
    let mapping = |flag: &str, e: urdfcal::data::MappingError, example: &str| {
        CliError::with_hint(format!("{flag} '{}': {}", e.entry, e.message), example)
    };
    let mut o = ReadOptions::default();
    if let Some(j) = &a.joint_map {
        o.joint_map = ReadOptions::parse_joint_map(j)
            .map_err(|e| mapping("--joint-map", e, "e.g. --joint-map left_s0=arm_joint_1"))?;
    }
    for c in &a.couple {
        o.couplings.push(
            c.parse::<Coupling>()
                .map_err(|e| mapping("--couple", e, "e.g. --couple joint_3=j3+j2"))?,
        );
    }
    Ok(o)
}

fn check_flags(a: &Args) -> CliResult<ImportOptions> {
    let positive = |flag: &str, v: f64, max: f64, unit: &str| {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(CliError::input(format!(
                "{flag} must be positive and at most {max} {unit}, got {}",
                fmt_num(v)
            )))
        }
    };
    if !(a.time_offset.is_finite() && a.time_offset.abs() <= 1e12) {
        return Err(CliError::input(format!(
            "--time-offset must be a finite number of seconds (at most 1e12), got {}",
            fmt_num(a.time_offset)
        )));
    }
    Ok(ImportOptions {
        dwell: positive("--dwell", a.dwell, 3600.0, "s")?,
        max_joint_speed: positive("--max-joint-speed", a.max_joint_speed, 10.0, "rad/s")?,
        time_offset: a.time_offset,
        ..ImportOptions::default()
    })
}

/// An import error as a CLI error, its hint on its own line.
fn import_error(flag: &str, e: ImportError) -> CliError {
    match e {
        ImportError::Data(d) => crate::input::at_flag(flag, data_error(d)),
        ImportError::Message {
            location,
            message,
            hint,
            ..
        } => CliError::Input {
            message: format!("{location}: {message}"),
            hint,
        },
        ImportError::Bag {
            file,
            message,
            hint,
            ..
        } => CliError::Input {
            message: format!("{file}: {message}"),
            hint,
        },
        ImportError::Unusable { reasons, hint } => CliError::Input {
            message: format!("nothing to import: {}", reasons.join("; ")),
            hint,
        },
        e => CliError::input(e),
    }
}

/// The mcap crate may panic on a malformed file; the library turns that panic into an
/// error naming the file, so its message is not printed.
fn quiet_mcap_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if info.location().is_some_and(|l| l.file().contains("/mcap-")) {
            return;
        }
        default(info)
    }));
}

pub fn run(a: Args) -> CliResult {
    quiet_mcap_panics();
    Files::new()
        .input("--urdf", a.robot.urdf.as_deref())
        .input("--joint-states", Some(&a.joint_states))
        .input("--tracker", Some(&a.tracker))
        .output("--out", Some(&a.out))
        .check()?;
    let units: LengthUnit = a.units.parse().map_err(|e: urdfcal::data::MappingError| {
        CliError::with_hint(
            format!("--units '{}': {}", e.entry, e.message),
            "--units m or --units mm",
        )
    })?;
    let opts = check_flags(&a)?;
    let read = options(&a)?;
    let r = a.robot.load()?;
    let names = r.chain.joint_names();
    let js = JointStates::from_path(&a.joint_states, &names, &read, a.topic.as_deref())
        .map_err(|e| import_error("--joint-states", e))?;
    let tracker =
        TrackerSamples::from_path(&a.tracker, units).map_err(|e| import_error("--tracker", e))?;
    crate::common::note_ignored(&tracker.file, &tracker.ignored_columns);
    let t0 = js.t[0];
    eprintln!(
        "note: {}{}: {} joint-state samples, times {} to {} s (below, times are seconds \
         after the first, +0 = {} s)",
        js.file,
        js.topic
            .as_ref()
            .map_or(String::new(), |t| format!(" ({t})")),
        js.len(),
        fmt_seconds(t0),
        fmt_seconds(js.t[js.len() - 1]),
        fmt_seconds(t0)
    );
    if js.skipped > 0 {
        eprintln!(
            "note: {}: {} of {} messages name none of the chain's joints (another \
             publisher on the topic?): skipped",
            js.file, js.skipped, js.messages
        );
    }
    if js.receive_times {
        eprintln!(
            "note: {}: some messages have no header.stamp: the receive times are used",
            js.file
        );
    }
    let imported = import(&js, &tracker, &opts).map_err(|e| import_error("--tracker", e))?;
    report(&imported, &tracker.file, t0, &opts);
    let limits = imported.poses.check_limits(&r.chain).map_err(data_error)?;
    if !limits.is_empty() {
        eprintln!("warning: {limits}");
    }
    let mut bytes = Vec::new();
    write_poses(&mut bytes, &imported.poses).map_err(anyhow::Error::from)?;
    write_or_stdout(Some(&a.out), &bytes)?;
    let mut sig: Vec<f64> = imported.poses.sigma().unwrap_or(&[]).to_vec();
    sig.sort_by(f64::total_cmp);
    eprintln!(
        "wrote {}: {} poses from {} stationary windows (sigma: median {} mm, largest {} mm)",
        a.out.display(),
        imported.poses.len(),
        imported.windows.len(),
        fmt_num(sig[sig.len() / 2] * 1e3),
        fmt_num(sig[sig.len() - 1] * 1e3)
    );
    Ok(())
}

/// Notes on the windows without a pose and the tracker samples outside the windows.
fn report(imp: &Imported, tracker: &str, t0: f64, o: &ImportOptions) {
    let rel = |t: f64| {
        let d = fmt_seconds(t - t0);
        if d.starts_with('-') {
            d
        } else {
            format!("+{d}")
        }
    };
    for (k, w) in imp.windows.iter().enumerate() {
        if w.pose.is_none() {
            eprintln!(
                "note: window {} ({} to {} s) has {} tracker sample(s), fewer than {}: no pose",
                k + 1,
                rel(w.start),
                rel(w.end),
                w.tracker_samples,
                o.min_samples.max(2)
            );
        }
    }
    if imp.outside.is_empty() {
        return;
    }
    // Group the outside samples by the gap between windows they fall in.
    let mut groups: Vec<(f64, f64, usize)> = Vec::new();
    let mut last_slot = usize::MAX;
    for &t in &imp.outside {
        let slot = imp.windows.partition_point(|w| w.start <= t);
        match groups.last_mut() {
            Some(g) if slot == last_slot => {
                g.1 = t;
                g.2 += 1;
            }
            _ => groups.push((t, t, 1)),
        }
        last_slot = slot;
    }
    let listed: Vec<String> = groups
        .iter()
        .take(MAX_GROUPS)
        .map(|(a, b, n)| format!("{} to {} s ({n})", rel(*a), rel(*b)))
        .collect();
    let more = groups.len().saturating_sub(MAX_GROUPS);
    let (before, after) = imp.outside_recording;
    eprintln!(
        "note: {tracker}: {} tracker sample(s) outside the stationary windows ({before} before \
         the first joint state, {after} after the last): {}{}",
        imp.outside.len(),
        listed.join(", "),
        if more > 0 {
            format!(", and {more} more groups")
        } else {
            String::new()
        }
    );
}
