//! Issue 8's restricted-range simulation: the held-out error of the full model with
//! weak parameters kept, fixed (the default) and chosen by cross-validation, and the
//! estimation bound. Seeded; run with
//!
//! ```text
//! cargo run -p urdfcal --example restricted_range [-- N FRACTION SIGMA_MM SEED [paper]]
//! ```
//!
//! (defaults 37 poses, the middle 30 % of every joint range, σ 1 mm, seed 1, the random
//! 2 mm / 2 mrad truth; `paper` for the paper's truth).

#[path = "../tests/select_common/mod.rs"]
mod select_common;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, d: f64| a.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
    let n = arg(0, 37.0) as usize;
    let fraction = arg(1, 0.3);
    let sigma = arg(2, 1.0) * 1e-3;
    let seed = arg(3, 1.0) as u64;
    let paper = a.get(4).is_some_and(|t| t == "paper");
    let s = select_common::scenario(n, fraction, sigma, seed, paper);
    println!(
        "Baxter ({} truth), {n} training poses in the middle {:.0} % of each joint range, \
         σ {:.2} mm, seed {seed}; {} validation poses outside that band",
        if paper {
            "the paper's"
        } else {
            "random 2 mm / 2 mrad"
        },
        fraction * 100.0,
        sigma * 1e3,
        s.validate.len()
    );
    println!(
        "{:<40} {:>6} {:>14} {:>13} {:>14}",
        "model", "params", "rms vs meas mm", "rms vs truth", "mean vs truth"
    );
    if std::env::var_os("DEVIATIONS").is_some() {
        deviations(&s);
    }
    let v = select_common::variants(&s);
    for (name, cal, h) in &v {
        println!(
            "{name:<40} {:>6} {:>14.3} {:>13.3} {:>14.3}",
            h.estimated,
            h.rms_vs_measured * 1e3,
            h.rms_vs_truth * 1e3,
            h.mean_vs_truth * 1e3
        );
        if std::env::var_os("DEBUG").is_some() {
            let lm = cal.lm.as_ref().unwrap();
            println!(
                "    lm {:?} legs {:?} rank {} refit {:?}",
                lm.termination,
                lm.legs
                    .iter()
                    .map(|l| (l.role.clone(), l.iterations, l.termination))
                    .collect::<Vec<_>>(),
                lm.rank,
                lm.refit.as_ref().map(|r| (&r.poorly_determined, &r.weak))
            );
        }
        for w in &cal.weak {
            println!(
                "    weak {}: std error {:.3} (threshold {:.3}) {}",
                w.name,
                w.std_error * 1e3,
                w.threshold * 1e3,
                if w.fixed { "fixed" } else { "kept" }
            );
        }
        if let Some(ms) = &cal.model_selection {
            for (k, c) in ms.candidates.iter().enumerate() {
                println!(
                    "    {} {:<44} cv rms {}",
                    if k == ms.chosen { "*" } else { " " },
                    c.name,
                    c.cv_rms_m
                        .map(|r| format!("{:.3} mm", r * 1e3))
                        .unwrap_or_else(|| format!(
                            "failed: {}",
                            c.error.clone().unwrap_or_default()
                        ))
                );
            }
        }
    }
    match select_common::bound_mean_vs_truth(&s, &v[0].1) {
        Some(b) => println!(
            "estimation bound (full model's {} parameters, mean vs truth): {:.3} mm",
            v[0].1.estimated.len(),
            b * 1e3
        ),
        None => println!("estimation bound: not available"),
    }
}

#[allow(dead_code)]
fn deviations(s: &select_common::Scenario) {
    let reg = urdfcal::params::Registry::new(&s.robot.chain);
    for (i, p) in reg.params.iter().enumerate() {
        let d = s.robot.true_params[i] - s.robot.nominal_params[i];
        if d != 0.0 {
            println!("  truth − nominal {}: {:.3}", p.name, d * 1e3);
        }
    }
}
