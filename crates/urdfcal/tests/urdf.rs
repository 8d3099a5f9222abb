//! URDF reading and writing: the parser (values, tolerated content, source positions),
//! its errors, the writer's golden tests, and the embedded Baxter URDF.

#[path = "urdf/embedded_baxter.rs"]
mod embedded_baxter;
#[path = "urdf/urdf_parse.rs"]
mod urdf_parse;
#[path = "urdf/urdf_parse_errors.rs"]
mod urdf_parse_errors;
#[path = "urdf/urdf_write.rs"]
mod urdf_write;
