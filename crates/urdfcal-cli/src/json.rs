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

/// What is wrong with a corrections `origins` object, as (message, hint): a joint's
/// `xyz` or `rpy` that is not an array of 3 numbers, a coordinate beyond
/// [`crate::checks::MAX_COORD_M`], an angle beyond [`crate::checks::MAX_JOINT_VALUE`].
/// `None` when nothing is (other mistakes are left to the typed reader).
pub fn origins_problem(origins: &Value) -> Option<(String, String)> {
    use crate::checks::{MAX_COORD_M, MAX_JOINT_VALUE};
    use urdfcal::show::{fmt_num, short_text};
    for (joint, entry) in origins.as_object()? {
        let Some(entry) = entry.as_object() else {
            continue;
        };
        for (key, limit, unit) in [("xyz", MAX_COORD_M, "m"), ("rpy", MAX_JOINT_VALUE, "rad")] {
            let Some(v) = entry.get(key) else { continue };
            let at = format!("joint {}: '{key}'", short_text(joint));
            let hint = format!("write \"{key}\": [a, b, c] ({unit})");
            let got = match v.as_array() {
                None => Some(kind(v).to_string()),
                Some(a) if a.len() != 3 => Some(format!("{} values", a.len())),
                Some(a) => a
                    .iter()
                    .find(|x| !x.is_number())
                    .map(|x| format!("{} among them", kind(x))),
            };
            if let Some(got) = got {
                return Some((format!("{at}: expected 3 numbers, got {got}"), hint));
            }
            let far = v
                .as_array()?
                .iter()
                .filter_map(Value::as_f64)
                .find(|x| x.abs() > limit);
            if let Some(x) = far {
                return Some((
                    format!(
                        "{at}: {} {unit} is beyond the plausibility limit of {} {unit}",
                        fmt_num(x),
                        fmt_num(limit)
                    ),
                    "corrections are absolute values in metres and radians".into(),
                ));
            }
        }
    }
    None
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
