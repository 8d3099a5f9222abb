use nalgebra::{Unit, Vector3};
use urdfcal::axis::orient::{orientations_from_axes, MeasuredAxis};
use urdfcal::sim::twin::*;
use urdfcal::sim::{paper, SimOptions};
use urdfcal::urdf::Urdf;

#[test]
#[ignore]
fn explore_truths() {
    let baxter = Urdf::baxter();
    let robot = paper_experiment_robot(&baxter).unwrap();
    let (s, _) = simulate_twin(
        robot.clone(),
        &baxter,
        &SimOptions::default(),
        &TwinOptions::none(),
    )
    .unwrap();
    let chain = &robot.chain;
    let mean = |p: &urdfcal::model::Params| {
        let k = chain.kinematics(p.as_slice());
        let v = &s.validate;
        (0..v.len())
            .map(|i| (k.tool_position(v.joints(i)) - v.measured()[i]).norm())
            .sum::<f64>()
            / v.len() as f64
    };
    println!(
        "rpy truth: nominal {:.3} mm",
        mean(&robot.nominal_params) * 1e3
    );
    // Axes truth: Table 1 axes at q = 0, signed like the nominal axes.
    let mut t = robot.true_params.clone();
    for j in 0..7 {
        t.set_dphi(j, &Vector3::zeros());
    }
    let kin = chain.kinematics(robot.nominal_params.as_slice());
    let mut frames = Vec::new();
    kin.world_from_links(&[0.0; 7], &mut frames);
    let ms: Vec<MeasuredAxis> = (0..7)
        .map(|j| {
            let nominal_axis =
                frames[chain.child_link(j)].rotation * chain.joints()[j].axis.into_inner();
            let mut a = Vector3::from(paper::TABLE1_AXES[j]);
            if a.dot(&nominal_axis) < 0.0 {
                a = -a;
            }
            println!(
                "joint {j}: nominal axis {:?} table1 {:?} angle {:.2} mrad",
                nominal_axis.as_slice(),
                a.normalize().as_slice(),
                a.angle(&nominal_axis) * 1e3
            );
            MeasuredAxis {
                joint: j,
                direction: Unit::new_normalize(a),
                q: vec![0.0; 7],
            }
        })
        .collect();
    orientations_from_axes(chain, &mut t, &ms).unwrap();
    let mut nom_axes_truth = robot.nominal_params.clone();
    for j in 0..7 {
        nom_axes_truth.set_dphi(j, &t.dphi(j));
    }
    // errors of nominal against the axes truth = rms of fk differences.
    let kt = chain.kinematics(t.as_slice());
    let kn = chain.kinematics(robot.nominal_params.as_slice());
    let ka = chain.kinematics(nom_axes_truth.as_slice());
    let kr = chain.kinematics(robot.true_params.as_slice());
    let v = &s.validate;
    let m = |a: &urdfcal::model::Kinematics, b: &urdfcal::model::Kinematics| {
        (0..v.len())
            .map(|i| (a.tool_position(v.joints(i)) - b.tool_position(v.joints(i))).norm())
            .sum::<f64>()
            / v.len() as f64
            * 1e3
    };
    println!(
        "axes truth: nominal {:.3}, axis-alone {:.3}; rpy-truth vs axes-truth {:.3}",
        m(&kn, &kt),
        m(&ka, &kt),
        m(&kr, &kt)
    );
    let mut rpy_axis_alone = robot.nominal_params.clone();
    for j in 0..7 {
        rpy_axis_alone.set_dphi(j, &robot.true_params.dphi(j));
    }
    let kra = chain.kinematics(rpy_axis_alone.as_slice());
    println!(
        "rpy truth: nominal {:.3}, axis-alone {:.3}",
        m(&kn, &kr),
        m(&kra, &kr)
    );
    for j in 0..7 {
        println!(
            "dphi rpy {:?}  axes {:?}",
            (robot.true_params.dphi(j) * 1e3).as_slice(),
            (t.dphi(j) * 1e3).as_slice()
        );
    }
}

fn rows(twin: &TwinOptions, frame: [f64; 6], seed: u64) -> Vec<(String, f64)> {
    use urdfcal::calibrate::compare::{compare, CompareData};
    use urdfcal::calibrate::twin::twin_methods;
    let baxter = Urdf::baxter();
    let robot = paper_experiment_robot(&baxter).unwrap();
    let robot = with_tracker_frame(
        robot,
        &Vector3::new(frame[0], frame[1], frame[2]),
        &Vector3::new(frame[3], frame[4], frame[5]),
    );
    let opts = SimOptions {
        seed,
        ..SimOptions::default()
    };
    let (s, _) = simulate_twin(robot, &baxter, &opts, twin).unwrap();
    let methods: Vec<_> = twin_methods(1e-3).into_iter().map(|m| m.spec).collect();
    let c = compare(
        &s.robot.chain,
        &s.robot.nominal_params,
        &CompareData {
            identify: &s.identify,
            validate: &s.validate,
            sweeps: Some(&s.sweeps),
            truth: Some(&s.robot.true_params),
            sigma_m: 1e-3,
        },
        &methods,
    );
    let mut out = vec![("nominal".to_string(), c.before.vs_measured.mean_m * 1e3)];
    for m in &c.methods {
        out.push((
            m.name.clone(),
            m.result
                .as_ref()
                .map(|(_, s)| s.vs_measured.mean_m * 1e3)
                .unwrap_or(f64::NAN),
        ));
    }
    out
}

#[test]
#[ignore]
fn explore_grid() {
    let grid: Vec<(f64, f64, f64)> = std::env::var("GRID")
        .unwrap_or("1,1,1".into())
        .split(';')
        .map(|g| {
            let v: Vec<f64> = g.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[1], v[2])
        })
        .collect();
    let eff = std::env::var("EFF").unwrap_or("all".into());
    for (c, b, j) in grid {
        let mut t = TwinOptions::default();
        if eff != "all" {
            t.effects = eff.split(',').map(|e| e.parse().unwrap()).collect();
        }
        t.compliance = t.compliance.map(|x| x * c);
        t.backlash_rad = t.backlash_rad.map(|x| x * b);
        t.jitter_rad = t.jitter_rad.map(|x| x * j);
        let seed: u64 = std::env::var("SEED")
            .map(|s| s.parse().unwrap())
            .unwrap_or(0);
        let r = rows(&t, DEFAULT_TRACKER_FRAME, seed);
        println!(
            "c={c} b={b} j={j}: {}",
            r.iter()
                .map(|(n, v)| format!("{}={:.2}", &n[..n.len().min(8)], v))
                .collect::<Vec<_>>()
                .join("  ")
        );
    }
}
