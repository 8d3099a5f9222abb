//! One module per subcommand.
mod applies;
pub mod apply;
pub mod axes;
pub mod calibrate;
pub mod compare;
pub mod demo;
pub mod export;
pub mod fk;
pub mod import;
pub mod info;
pub mod model_print;
pub mod params;
pub mod plan;
pub mod simulate;
pub mod study;
pub mod torques;
pub mod validate;
