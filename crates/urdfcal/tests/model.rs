//! The kinematic model: chain extraction, the parameter registry, forward kinematics
//! (naive reference and Pinocchio's golden frames), Jacobians and `Chain::origins`.

mod common;

#[path = "model/model_chain.rs"]
mod model_chain;
#[path = "model/model_fk.rs"]
mod model_fk;
#[path = "model/model_golden.rs"]
mod model_golden;
#[path = "model/model_jacobian.rs"]
mod model_jacobian;
#[path = "model/model_origins.rs"]
mod model_origins;
#[path = "model/model_params.rs"]
mod model_params;
