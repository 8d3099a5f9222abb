//! Attribute values: whitespace-separated numbers, and byte offset → line:column.
//!
//! A URDF number is whatever Rust's `f64::from_str` accepts (`1.57079632679`, `-0`,
//! `1e-3`, `+2`, `.5`), separated by any whitespace (spaces, tabs, newlines), with
//! surrounding whitespace ignored. NaN and infinities are refused.

use crate::show::short_text;

/// Start offsets of the lines of a text, to turn byte offsets into 1-based line and
/// column (columns count characters, as roxmltree's do) in `O(log lines)`.
pub(super) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub(super) fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// 1-based (line, column) of byte `byte` of `text` (the text given to `new`).
    pub(super) fn pos(&self, text: &str, byte: usize) -> (u32, u32) {
        let byte = byte.min(text.len());
        let line = self.starts.partition_point(|&s| s <= byte).max(1);
        let start = self.starts[line - 1];
        let col = match text.get(start..byte) {
            Some(s) => s.chars().count() + 1,
            None => byte - start + 1,
        };
        (to_u32(line), to_u32(col))
    }
}

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

/// What is wrong with an attribute value, and where (byte offset inside the value).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct NumberError {
    pub offset: usize,
    pub message: String,
}

/// Parses exactly `N` whitespace-separated finite numbers.
pub(super) fn parse_numbers<const N: usize>(value: &str) -> Result<[f64; N], NumberError> {
    let mut out = [0.0; N];
    let mut count = 0;
    for (offset, token) in tokens(value) {
        let x = parse_token(value, offset, token, N)?;
        if count < N {
            out[count] = x;
        }
        count += 1;
    }
    if count == N {
        return Ok(out);
    }
    let message = match (N, count) {
        (1, 0) => "expected a number, got an empty value".to_string(),
        (1, _) => format!("expected one number, got {count}: {}", short_text(value)),
        (_, 0) => format!("expected {N} numbers separated by spaces, got an empty value"),
        _ => format!(
            "expected {N} numbers separated by spaces, got {count}: {}",
            short_text(value)
        ),
    };
    Err(NumberError { offset: 0, message })
}

fn parse_token(value: &str, offset: usize, token: &str, n: usize) -> Result<f64, NumberError> {
    let fail = |offset: usize, message: String| Err(NumberError { offset, message });
    match token.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => fail(
            offset,
            format!("{} is not a finite number", short_text(token)),
        ),
        Err(_) if token.contains("${") || token.contains("$(") => fail(
            offset,
            format!(
                "{} is an unexpanded xacro expression: run xacro on the file first",
                short_text(token)
            ),
        ),
        Err(_) if n > 1 && value.contains(',') => fail(
            0,
            format!(
                "expected {n} numbers separated by spaces, got {}",
                short_text(value)
            ),
        ),
        Err(_) if token.contains(',') => fail(
            offset,
            format!(
                "{} is not a number (use '.' as the decimal separator)",
                short_text(token)
            ),
        ),
        Err(_) => fail(offset, format!("{} is not a number", short_text(token))),
    }
}

/// Whitespace-separated tokens with their byte offsets in `value`.
fn tokens(value: &str) -> impl Iterator<Item = (usize, &str)> {
    value
        .split(char::is_whitespace)
        .filter(|t| !t.is_empty())
        .map(move |t| (t.as_ptr() as usize - value.as_ptr() as usize, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_ros_accepts() {
        let [half_pi] = parse_numbers::<1>("1.57079632679").unwrap();
        assert!((half_pi - std::f64::consts::FRAC_PI_2).abs() < 1e-11);
        assert_eq!(parse_numbers::<1>(" +2 "), Ok([2.0]));
        assert_eq!(parse_numbers::<1>("1e-3"), Ok([1e-3]));
        assert_eq!(parse_numbers::<1>(".5"), Ok([0.5]));
        let z = parse_numbers::<1>("-0").unwrap()[0];
        assert!(z == 0.0 && z.is_sign_negative());
        assert_eq!(
            parse_numbers::<3>("\t0.1\n  -2E+1   3. "),
            Ok([0.1, -20.0, 3.0])
        );
    }

    #[test]
    fn numbers_refused_with_reason() {
        let e = parse_numbers::<3>("0.1,0.2,0.3").unwrap_err();
        assert_eq!(
            e.message,
            "expected 3 numbers separated by spaces, got '0.1,0.2,0.3'"
        );
        let e = parse_numbers::<3>("0 1").unwrap_err();
        assert_eq!(
            e.message,
            "expected 3 numbers separated by spaces, got 2: '0 1'"
        );
        assert!(parse_numbers::<3>("1 2 3 4").is_err());
        assert!(parse_numbers::<3>("")
            .unwrap_err()
            .message
            .contains("empty"));
        let e = parse_numbers::<3>("0 abc 1").unwrap_err();
        assert_eq!((e.offset, e.message.as_str()), (2, "'abc' is not a number"));
        let e = parse_numbers::<3>("0 0 nan").unwrap_err();
        assert_eq!(
            (e.offset, e.message.as_str()),
            (4, "'nan' is not a finite number")
        );
        assert!(parse_numbers::<1>("inf")
            .unwrap_err()
            .message
            .contains("finite"));
        assert!(parse_numbers::<1>("-Infinity").is_err());
        assert!(parse_numbers::<1>("1,5")
            .unwrap_err()
            .message
            .contains("decimal separator"));
        assert!(parse_numbers::<1>("${pi/2}")
            .unwrap_err()
            .message
            .contains("xacro"));
        assert!(parse_numbers::<1>("0x10").is_err());
        assert!(parse_numbers::<1>("1 2")
            .unwrap_err()
            .message
            .contains("expected one number, got 2"));
    }

    #[test]
    fn line_index_counts_characters() {
        let text = "ab\nçd\r\nxyz";
        let li = LineIndex::new(text);
        assert_eq!(li.pos(text, 0), (1, 1));
        assert_eq!(li.pos(text, 2), (1, 3));
        assert_eq!(li.pos(text, 3), (2, 1));
        // 'ç' is two bytes but one column.
        assert_eq!(li.pos(text, 5), (2, 2));
        assert_eq!(li.pos(text, 8), (3, 1));
        assert_eq!(li.pos(text, 1000), (3, 4));
    }
}
