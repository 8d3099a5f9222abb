//! The paper's method and results: parameter extraction (Table 3), the screw-axis
//! method, noise-free recovery and the simulation study (Table 4).

#[path = "paper/paper_axes.rs"]
mod paper_axes;
#[path = "paper/paper_recovery.rs"]
mod paper_recovery;
#[path = "paper/paper_scheme.rs"]
mod paper_scheme;
#[path = "paper/paper_study.rs"]
mod paper_study;
#[path = "paper/paper_study_rows.rs"]
mod paper_study_rows;
