//! Reading the JSON files (corrections, reports): a UTF-8 byte-order mark is skipped, a
//! key given twice in one object is an error (serde_json would keep the last one
//! silently), and syntax errors say what was expected where (`file:line:col`), a
//! truncated file as "unexpected end of file".

use crate::common::{CliError, CliResult};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::fmt;

/// Parses `text` (the contents of `file`) into a JSON value; `hint` says what the file
/// should hold.
pub fn parse(file: &str, text: &str, hint: &str) -> CliResult<Value> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let value = NoDuplicates
        .deserialize(&mut de)
        .and_then(|v| de.end().map(|()| v))
        .map_err(|e| syntax_error(file, &e, hint))?;
    Ok(value)
}

/// `file:line:col: what` from a serde_json error, a truncated file said so.
fn syntax_error(file: &str, e: &serde_json::Error, hint: &str) -> CliError {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let what = full.strip_suffix(&suffix).unwrap_or(&full);
    let what = match e.classify() {
        serde_json::error::Category::Eof => {
            format!("unexpected end of file ({what}): the file is truncated")
        }
        _ => what.to_string(),
    };
    CliError::with_hint(format!("{file}:{}:{}: {what}", e.line(), e.column()), hint)
}

/// A [`Value`] built by hand, refusing a key that an object already has.
struct NoDuplicates;

impl<'de> DeserializeSeed<'de> for NoDuplicates {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for NoDuplicates {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(NoDuplicates)? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(de::Error::custom(format_args!(
                    "duplicate key {}: a key may appear once per object",
                    urdfcal::show::short_text(&key)
                )));
            }
            let v = map.next_value_seed(NoDuplicates)?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Checks the shape and plausibility of a corrections `origins` object: each joint's
/// `xyz` and `rpy` are arrays of 3 numbers, coordinates within
/// [`crate::checks::MAX_COORD_M`], angles within [`crate::checks::MAX_JOINT_VALUE`].
pub fn check_origins(file: &str, origins: &Value) -> CliResult {
    use crate::checks::{MAX_COORD_M, MAX_JOINT_VALUE};
    use urdfcal::show::{fmt_num, short_text};
    let Some(obj) = origins.as_object() else {
        return Ok(()); // the typed reader names the wrong type
    };
    for (joint, entry) in obj {
        let Some(entry) = entry.as_object() else {
            continue;
        };
        for (key, limit, unit) in [("xyz", MAX_COORD_M, "m"), ("rpy", MAX_JOINT_VALUE, "rad")] {
            let Some(v) = entry.get(key) else { continue };
            let at = format!("{file}: origins.{}.{key}", short_text(joint));
            let hint = format!("write \"{key}\": [a, b, c] ({unit})");
            let Some(arr) = v.as_array() else {
                return Err(CliError::with_hint(
                    format!("{at}: expected 3 numbers, got {}", kind(v)),
                    hint,
                ));
            };
            if arr.len() != 3 {
                return Err(CliError::with_hint(
                    format!("{at}: expected 3 numbers, got {} values", arr.len()),
                    hint,
                ));
            }
            for x in arr {
                let Some(x) = x.as_f64() else {
                    return Err(CliError::with_hint(
                        format!("{at}: expected 3 numbers, got {}", kind(x)),
                        hint,
                    ));
                };
                if x.abs() > limit {
                    return Err(CliError::with_hint(
                        format!(
                            "{at}: {} {unit} is beyond the plausibility limit of {} {unit}",
                            fmt_num(x),
                            fmt_num(limit)
                        ),
                        "corrections are absolute values in metres and radians",
                    ));
                }
            }
        }
    }
    Ok(())
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
