//! Catalogue cases of several targets per pose and 6-D poses (issue 10).
use super::{case, Case};

pub fn targets() -> Vec<Case> {
    let tools = "--tool A=0.003,0.004,0.162 --tool B=0.05,0,0.15";
    let r = "--urdf nominal.urdf --tip left_wrist";
    vec![
        case(
            "three targets with gaps: lm",
            &format!("calibrate {r} {tools} --poses tgt_identify.csv --validate tgt_validate.csv --out o.urdf"),
            0,
            &[],
        )
        .stdout(&["target A", "target B"]),
        case(
            "a 6-D file: lm",
            &format!("calibrate {r} --tool 0.003,0.004,0.162 --poses six_identify.csv --validate six_validate.csv --out o.urdf"),
            0,
            &[],
        )
        .stdout(&["orientation error on six_identify.csv"]),
        case(
            "targets: validate",
            &format!("validate {r} {tools} --poses tgt_validate.csv"),
            0,
            &[],
        )
        .stdout(&["targets B, A", "rows", "target  rows"]),
        case(
            "targets: compare (the linear methods say why they fail)",
            &format!("compare {r} {tools} --poses tgt_identify.csv --validate tgt_validate.csv"),
            0,
            &["method 'kf' fits one point per pose", "lm"],
        )
        .stdout(&["lm", "ekf"]),
        case("targets: fk", &format!("fk {r} --joints tgt_validate.csv"), 0, &["target"]),
        case(
            "fk with one tool point per target",
            &format!("fk {r} {tools} --joints tgt_validate.csv"),
            0,
            &[],
        )
        .stdout(&["x_A,y_A,z_A,x_B,y_B,z_B,qx"]),
        case(
            "kf on several targets",
            &format!("calibrate {r} {tools} --poses tgt_identify.csv --method kf --out o.urdf"),
            2,
            &["tgt_identify.csv", "--method kf", "target column", "--method lm"],
        ),
        case(
            "lsq on 6-D poses",
            &format!("calibrate {r} --poses six_identify.csv --method lsq --out o.urdf"),
            2,
            &["six_identify.csv", "orientations", "--method lm"],
        ),
        case(
            "a tool point for an unknown target",
            &format!("calibrate {r} {tools} --tool C=0,0,0.1 --poses tgt_identify.csv --out o.urdf"),
            2,
            &["--tool C=", "no target 'C'", "its targets: B, A"],
        ),
        case(
            "a named tool point without a target column",
            &format!("calibrate {r} --tool A=0,0,0.1 --poses identify.csv --out o.urdf"),
            2,
            &["--tool A=", "target column", "--tool X,Y,Z"],
        ),
        case(
            "--tool X,Y,Z twice",
            &format!("calibrate {r} --tool 0,0,0.1 --tool 0,0,0.2 --poses identify.csv --out o.urdf"),
            2,
            &["more than once"],
        ),
        case(
            "a target whose joints differ from its pose's",
            &format!("calibrate {r} {tools} --poses tgt_near.csv --out o.urdf"),
            2,
            &["tgt_near.csv:3", "left_e1", "line 2", "repeat its joint values"],
        ),
        case(
            "a target measured twice at one pose",
            &format!("calibrate {r} {tools} --poses tgt_twice.csv --out o.urdf"),
            2,
            &["tgt_twice.csv:3", "target", "twice"],
        ),
        case(
            "one pose label with other joint values",
            &format!("calibrate {r} {tools} --poses tgt_pose.csv --out o.urdf"),
            2,
            &["tgt_pose.csv:3", "pose '1'", "line 2"],
        ),
        case(
            "a non-unit quaternion",
            &format!("calibrate {r} --poses q_bad.csv --out o.urdf"),
            2,
            &["q_bad.csv:2", "qx,qy,qz,qw", "norm", "unit quaternion"],
        ),
        case(
            "sigma_rot of 2 rad",
            &format!("calibrate {r} --poses srot_big.csv --out o.urdf"),
            2,
            &["srot_big.csv:3", "sigma_rot", "radians"],
        ),
        case(
            "validation targets the identification lacks",
            &format!("calibrate {r} --tool 0.003,0.004,0.162 --poses identify.csv --validate tgt_validate.csv --out o.urdf"),
            2,
            &["--validate", "tgt_validate.csv", "has a target column (B, A)", "one tool point"],
        ),
        case(
            "simulate --targets with one target",
            "simulate --out s --targets A=0,0,0.1",
            2,
            &["--targets", "at least two targets"],
        ),
        case(
            "simulate --targets without NAME=",
            "simulate --out s --targets 0,0,0.1,B=0,0,0.2",
            2,
            &["--targets", "NAME="],
        ),
        case(
            "simulate --missing-every without --targets",
            "simulate --out s --missing-every 3",
            2,
            &["--missing-every needs --targets"],
        ),
        case(
            "simulate --orientations beyond 1 rad",
            "simulate --out s --orientations 5000",
            2,
            &["--orientations", "5000"],
        ),
    ]
}
