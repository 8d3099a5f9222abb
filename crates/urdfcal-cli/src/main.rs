//! `urdfcal`: calibrate the kinematics of a robot arm described by a ROS URDF file.
//!
//! Exit codes: 0 success, 2 bad usage or bad input (the message names what is wrong,
//! with a `hint:` line where the fix is known), 3 a fit `calibrate` refuses as unusable
//! (written only with `--force`, which still exits 3) or targets `compensate` cannot
//! reach, 1 internal failure.

mod checks;
mod cmd;
mod common;
mod input;
mod json;
mod progress;
mod table;
mod targets;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "urdfcal",
    version,
    about = "Kinematic calibration of robot arms described by ROS URDF files",
    long_about = "Kinematic calibration of robot arms described by ROS URDF files.\n\n\
                  Every command's --urdf defaults to the embedded Baxter model \
                  (chain base -> left_hand_link). Units: metres and radians in files and \
                  JSON; millimetres and degrees only in printed tables."
)]
struct Cli {
    /// No progress bars (they are drawn on stderr only when it is a terminal).
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the link tree, the chain, its joints and its parameters.
    Info(cmd::info::Args),
    /// Forward kinematics of the joint vectors in a CSV file.
    Fk(cmd::fk::Args),
    /// Gravity torques (holding torques) of the joint vectors in a CSV file.
    Torques(cmd::torques::Args),
    /// Write a URDF with corrected joint origins from a corrections JSON file.
    Apply(cmd::apply::Args),
    /// The paper's parameter extraction: which origin coordinates are identifiable.
    Params(cmd::params::Args),
    /// Simulate a robot and its measurements (poses, sweeps) into a folder.
    Simulate(cmd::simulate::Args),
    /// Position errors of a (calibrated) model on measured poses.
    Validate(cmd::validate::Args),
    /// Identify the geometry from poses and/or sweeps; write the corrected URDF.
    Calibrate(cmd::calibrate::Args),
    /// Fit joint axes from a sweeps file (the screw-axis method).
    Axes(cmd::axes::Args),
    /// The paper's simulation study on the embedded Baxter, old and corrected methods.
    Demo(cmd::demo::Args),
    /// Monte Carlo study: every method over seeded trials, against the bound.
    Study(cmd::study::Args),
    /// Every method on the same data, with the noise floor and the bound.
    Compare(cmd::compare::Args),
    /// Plan a campaign: the joint vectors that identify the parameters best, or the
    /// axis method's sweep schedule.
    Plan(cmd::plan::Args),
    /// Import a recorded campaign: ROS joint states and tracker samples as a poses
    /// file, one pose per stationary window.
    Import(cmd::import::Args),
    /// The joint commands that make the calibrated arm reach given targets (points, or
    /// joint vectors planned with the nominal model).
    Compensate(cmd::compensate::Args),
}

/// The command line, with negative numbers taken as option values (`--noise-mm -1` is
/// then refused by the option's own check, not by clap as an unknown argument).
fn parse_args() -> Cli {
    let negative_numbers = |c: clap::Command| {
        c.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
    };
    let mut cmd = negative_numbers(Cli::command());
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    for n in names {
        cmd = cmd.mut_subcommand(n, negative_numbers);
    }
    let matches = cmd.get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

fn main() {
    // Behave like other Unix tools when the reader of stdout goes away (`| head`).
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = parse_args();
    progress::set_quiet(cli.quiet);
    let result = match cli.command {
        Command::Info(a) => cmd::info::run(a),
        Command::Fk(a) => cmd::fk::run(a),
        Command::Torques(a) => cmd::torques::run(a),
        Command::Apply(a) => cmd::apply::run(a),
        Command::Params(a) => cmd::params::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Validate(a) => cmd::validate::run(a),
        Command::Calibrate(a) => cmd::calibrate::run(a),
        Command::Axes(a) => cmd::axes::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Study(a) => cmd::study::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Plan(a) => cmd::plan::run(a),
        Command::Import(a) => cmd::import::run(a),
        Command::Compensate(a) => cmd::compensate::run(a),
    };
    if let Err(e) = result {
        std::process::exit(e.report());
    }
}
