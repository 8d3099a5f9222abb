//! The digital twin of the paper's experiment (`sim::twin`): reproducibility, each
//! effect on its own, the tracker frame, and the tuned Table 6.

#[path = "twin/twin_effects.rs"]
mod twin_effects;
#[path = "twin/twin_study.rs"]
mod twin_study;
#[path = "twin/twin_table6.rs"]
mod twin_table6;
