//! Names the user typed: suggestions for a misspelt one, and parsing the spelling of
//! an option value.

/// Up to three of `names` close to `wanted`, nearest first: the same name with a
/// `prefix_` added or dropped (`s0` for `left_s0`), one within a case-insensitive edit
/// distance of about a third of its length, or one containing it (or contained in it).
pub(crate) fn suggest<'a>(wanted: &str, names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let lower = wanted.to_lowercase();
    let max_dist = (wanted.chars().count() / 3).max(2);
    let prefixed = |long: &str, short: &str| long.ends_with(&format!("_{short}"));
    let mut scored: Vec<(usize, &str)> = names
        .filter_map(|n| {
            let nl = n.to_lowercase();
            if nl == lower && n != wanted {
                return Some((0, n));
            }
            if prefixed(&lower, &nl) || prefixed(&nl, &lower) {
                return Some((1, n));
            }
            let d = strsim::levenshtein(&lower, &nl);
            if d <= max_dist {
                Some((d, n))
            } else if !lower.is_empty() && (nl.contains(&lower) || lower.contains(&nl)) {
                Some((max_dist + 1 + nl.len().abs_diff(lower.len()), n))
            } else {
                None
            }
        })
        .collect();
    scored.sort();
    scored.dedup_by(|a, b| a.1 == b.1);
    scored
        .into_iter()
        .take(3)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// An option value that is none of the valid spellings.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} '{input}'; valid: {}", valid.join(", "))]
#[non_exhaustive]
pub struct ParseNameError {
    /// What was parsed ("method", "filter preset", ...).
    pub what: &'static str,
    /// What was given.
    pub input: String,
    /// The valid spellings.
    pub valid: Vec<&'static str>,
}

/// The value of `all` whose spelling (`name`) is `s` (surrounding blanks ignored,
/// case-insensitive).
pub(crate) fn parse_name<T: Copy>(
    s: &str,
    what: &'static str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T, ParseNameError> {
    let t = s.trim().to_ascii_lowercase();
    all.iter()
        .copied()
        .find(|v| name(*v) == t)
        .ok_or_else(|| ParseNameError {
            what,
            input: s.to_string(),
            valid: all.iter().map(|v| name(*v)).collect(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_cover_typos_prefixes_and_containment() {
        let names = ["left_hand_link", "left_s0", "right_hand_link", "base"];
        let s = suggest("left_hnd_link", names.iter().copied());
        assert_eq!(s[0], "left_hand_link");
        assert_eq!(suggest("s0", names.iter().copied())[0], "left_s0");
        assert_eq!(suggest("hand", names.iter().copied()).len(), 2);
        assert!(suggest("zzzzzzzz", names.iter().copied()).is_empty());
    }
}
