//! Joint-axis estimation from circle sweeps: the fit, `combine`, and Monte Carlo
//! against first-order theory.

mod axis_common;

#[path = "axis/axis_combine.rs"]
mod axis_combine;
#[path = "axis/axis_fit.rs"]
mod axis_fit;
#[path = "axis/axis_monte_carlo.rs"]
mod axis_monte_carlo;
#[path = "axis/axis_unwrap.rs"]
mod axis_unwrap;
