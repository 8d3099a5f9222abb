//! Numbers and cells as error messages show them.
//!
//! * [`fmt_num`]: at most 6 significant digits, scientific notation outside
//!   `[1e-4, 1e6)` (`1e308`, not the 309 digits of Rust's `{}`), trailing zeros dropped.
//! * [`short_list`]: at most [`MAX_NOTED`] names of a list, then "... and N more".
//! * [`short_text`]: a cell or name longer than [`MAX_SHOWN_CHARS`] characters is cut
//!   to its first 40 characters and its length in characters
//!   (`'aaaa…' (10000000 characters)`), so that a huge cell is never echoed whole.

/// Text longer than this many characters is shortened by [`short_text`].
pub const MAX_SHOWN_CHARS: usize = 60;

/// `v` with at most 6 significant digits: `0.001`, `1.23457`, `1e308`, `-2.5e-7`.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        // Rounding may carry to one more digit (999999.5 -> 1000000): scientific then.
        let digits = s.chars().filter(|c| c.is_ascii_digit()).count();
        if s.contains('.') {
            let t = s.trim_end_matches('0').trim_end_matches('.');
            return t.to_string();
        }
        if digits <= 6 {
            return s;
        }
    }
    let s = format!("{v:.5e}");
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    format!("{mantissa}e{exp}")
}

/// `'text'` quoted, or its first 40 characters, `…` and its length when longer than
/// [`MAX_SHOWN_CHARS`] characters.
pub fn short_text(text: &str) -> String {
    let n = text.chars().count();
    if n <= MAX_SHOWN_CHARS {
        format!("'{text}'")
    } else {
        let head: String = text.chars().take(40).collect();
        format!("'{head}…' ({n} characters)")
    }
}

/// At most this many items are listed by [`short_list`].
pub const MAX_NOTED: usize = 10;

/// `a, b, c` with at most [`MAX_NOTED`] items (each shortened by [`short_text`] when
/// longer than [`MAX_SHOWN_CHARS`] characters), then "... and N more".
pub fn short_list(items: &[String]) -> String {
    let shown: Vec<String> = items
        .iter()
        .take(MAX_NOTED)
        .map(|c| {
            if c.chars().count() > MAX_SHOWN_CHARS {
                short_text(c)
            } else {
                c.clone()
            }
        })
        .collect();
    let more = items.len().saturating_sub(MAX_NOTED);
    if more > 0 {
        format!("{} ... and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_list_cuts_items_and_long_names() {
        let v = |n: usize| (0..n).map(|i| format!("c{i}")).collect::<Vec<_>>();
        assert_eq!(short_list(&v(2)), "c0, c1");
        assert_eq!(
            short_list(&v(MAX_NOTED)).matches(", ").count(),
            MAX_NOTED - 1
        );
        assert!(short_list(&v(MAX_NOTED + 2)).ends_with("c9 ... and 2 more"));
        let long = vec!["x".repeat(MAX_SHOWN_CHARS + 1)];
        assert_eq!(short_list(&long), short_text(&long[0]));
    }

    #[test]
    fn six_significant_digits_at_most() {
        let cases = [
            (0.0, "0"),
            (1.0, "1"),
            (0.001, "0.001"),
            (1.0 / 3.0, "0.333333"),
            (123456.7, "123457"),
            (999999.7, "1e6"),
            (-2.5e-7, "-2.5e-7"),
            (1e308, "1e308"),
            (f64::MAX, "1.79769e308"),
            (100.0, "100"),
            (1e15, "1e15"),
            (-0.00012345678, "-0.000123457"),
        ];
        for (v, want) in cases {
            let got = fmt_num(v);
            assert_eq!(got, want, "{v:e}");
            let digits = got
                .split('e')
                .next()
                .unwrap()
                .trim_start_matches(['-', '0', '.'])
                .chars()
                .filter(|c| c.is_ascii_digit())
                .count();
            assert!(digits <= 6, "{got}");
            // The shown number is the value to 6 significant digits.
            let back: f64 = got.parse().unwrap();
            assert!((back - v).abs() <= 5e-6 * v.abs(), "{got} vs {v:e}");
        }
        assert_eq!(fmt_num(f64::NAN), "NaN");
    }

    #[test]
    fn long_text_cut_with_its_length() {
        assert_eq!(short_text("abc"), "'abc'");
        let long = "x".repeat(10_000_000);
        let s = short_text(&long);
        assert!(s.len() < 100, "{s}");
        assert!(s.contains("(10000000 characters)"), "{s}");
        let s = short_text(&"é".repeat(61));
        assert!(s.contains("(61 characters)"), "{s}");
    }
}
