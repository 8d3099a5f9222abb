//! Mutations of a byte string: byte flips, chunk insertion and deletion, splicing two
//! inputs, numbers replaced by extreme values, long runs, duplicated lines, elements
//! and keys, renamed names, truncation, a BOM, CRLF and lone CR line ends.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Numbers a reader must refuse or survive.
pub const EXTREME_NUMBERS: &[&str] = &[
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e309",
    "1e400",
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "Infinity",
    "-0",
    "-0.0",
    "0",
    "4.9e-324",
    "1e-320",
    "2.2250738585072014e-308",
    "1e15",
    "1e4",
    "10000.0001",
    "100.000001",
    "-100.000001",
    "0.1000001",
    "1.0000001",
    "20.0000001",
    "99999999999999999999999999999999",
    "18446744073709551616",
    "-9223372036854775809",
    "4294967296",
    "0x10",
    "1_000",
    "1,5",
    "1.5.5",
    "+",
    "-",
    ".",
    "e5",
    "1e",
    "1e+",
    "--1",
    "+-1",
    "١",
    "1\u{0}",
    "",
    " ",
    "true",
    "null",
    "[]",
    "{}",
];

/// Bytes worth writing over another byte.
const INTERESTING_BYTES: &[u8] = b"\0\xff\x80\xc3\"'<>/=&;,.:[]{}#\\\n\r\t -+e0159";

fn pick<'a, T>(rng: &mut ChaCha8Rng, xs: &'a [T]) -> &'a T {
    &xs[rng.random_range(0..xs.len())]
}

fn pos(rng: &mut ChaCha8Rng, len: usize) -> usize {
    rng.random_range(0..=len)
}

/// A random span `[a, b)` of at most `max` bytes.
fn span(rng: &mut ChaCha8Rng, len: usize, max: usize) -> (usize, usize) {
    let a = pos(rng, len);
    let b = (a + rng.random_range(0..=max)).min(len);
    (a, b)
}

/// Spans of numbers (`[-+]?digits[.digits][e[-+]digits]`) in `x`.
fn numbers(x: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < x.len() {
        let start = i;
        if matches!(x[i], b'-' | b'+')
            && x.get(i + 1)
                .is_some_and(|c| c.is_ascii_digit() || *c == b'.')
        {
            i += 1;
        }
        let digits = i;
        while i < x.len() && (x[i].is_ascii_digit() || x[i] == b'.') {
            i += 1;
        }
        if i > digits {
            if i < x.len() && matches!(x[i], b'e' | b'E') {
                let mut j = i + 1;
                if j < x.len() && matches!(x[j], b'-' | b'+') {
                    j += 1;
                }
                let d = j;
                while j < x.len() && x[j].is_ascii_digit() {
                    j += 1;
                }
                if j > d {
                    i = j;
                }
            }
            out.push((start, i));
        } else {
            i = start + 1;
        }
    }
    out
}

/// Spans of quoted strings (without the quotes) in `x`.
fn quoted(x: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open: Option<(u8, usize)> = None;
    for (i, &c) in x.iter().enumerate() {
        match open {
            None if c == b'"' || c == b'\'' => open = Some((c, i + 1)),
            Some((q, s)) if c == q => {
                out.push((s, i));
                open = None;
            }
            _ => {}
        }
    }
    out
}

/// Line spans (with their line end) in `x`.
fn lines(x: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = 0;
    for (i, &c) in x.iter().enumerate() {
        if c == b'\n' {
            out.push((s, i + 1));
            s = i + 1;
        }
    }
    if s < x.len() {
        out.push((s, x.len()));
    }
    out
}

/// A span from a random opening delimiter to its matching closer (`<..>`, `<tag ..
/// </tag>` approximated by the next `>`, `{..}`, `[..]`, `"..",`).
fn delimited(rng: &mut ChaCha8Rng, x: &[u8]) -> Option<(usize, usize)> {
    let (open, close) = *pick(
        rng,
        &[(b'<', b'>'), (b'{', b'}'), (b'[', b']'), (b'"', b',')],
    );
    let starts: Vec<usize> = x
        .iter()
        .enumerate()
        .filter(|(_, &c)| c == open)
        .map(|(i, _)| i)
        .collect();
    if starts.is_empty() {
        return None;
    }
    let a = *pick(rng, &starts);
    let mut depth = 0i32;
    for (i, &c) in x.iter().enumerate().skip(a) {
        if c == open && open != close {
            depth += 1;
        }
        if c == close {
            depth -= 1;
            if depth <= 0 {
                return Some((a, i + 1));
            }
        }
    }
    None
}

fn splice_in(x: &mut Vec<u8>, (a, b): (usize, usize), with: &[u8]) {
    x.splice(a..b, with.iter().copied());
}

/// One mutation of `x` (`other` is a second input for splicing).
fn mutate_once(rng: &mut ChaCha8Rng, x: &mut Vec<u8>, other: &[u8], dict: &[&str]) {
    let len = x.len();
    match rng.random_range(0..20u32) {
        0 if len > 0 => {
            let i = rng.random_range(0..len);
            x[i] ^= 1 << rng.random_range(0..8);
        }
        1 if len > 0 => {
            let i = rng.random_range(0..len);
            x[i] = *pick(rng, INTERESTING_BYTES);
        }
        2 => {
            let s = span(rng, len, 64);
            x.drain(s.0..s.1);
        }
        3 => {
            // Copy a chunk of the input elsewhere.
            let (a, b) = span(rng, len, 256);
            let chunk = x[a..b].to_vec();
            let at = pos(rng, len);
            splice_in(x, (at, at), &chunk);
        }
        4 | 5 => {
            let tok = pick(rng, dict).as_bytes().to_vec();
            let at = pos(rng, len);
            splice_in(x, (at, at), &tok);
        }
        6 => {
            // Splice: a prefix of this input and a suffix of the other.
            let a = pos(rng, len);
            let b = pos(rng, other.len());
            x.truncate(a);
            x.extend_from_slice(&other[b..]);
        }
        7..=9 => {
            let nums = numbers(x);
            if !nums.is_empty() {
                let s = *pick(rng, &nums);
                let v = pick(rng, EXTREME_NUMBERS).as_bytes().to_vec();
                splice_in(x, s, &v);
            }
        }
        10 => {
            // A long run: one byte, or a copied chunk, repeated.
            let n = rng.random_range(16..20_000usize);
            let at = pos(rng, len);
            let unit: Vec<u8> = if rng.random_bool(0.5) || len == 0 {
                vec![*pick(rng, b"a0 ,\"<[{9.")]
            } else {
                let (a, b) = span(rng, len, 32);
                x[a..b.max(a + 1).min(len)].to_vec()
            };
            let run: Vec<u8> = unit.iter().copied().cycle().take(n).collect();
            splice_in(x, (at, at), &run);
        }
        11 => {
            // Duplicate a line (an element, a CSV row, a JSON key).
            let ls = lines(x);
            if !ls.is_empty() {
                let (a, b) = *pick(rng, &ls);
                let line = x[a..b].to_vec();
                splice_in(x, (b, b), &line);
            }
        }
        12 => {
            if let Some((a, b)) = delimited(rng, x) {
                let chunk = x[a..b].to_vec();
                splice_in(x, (b, b), &chunk);
            }
        }
        13 => {
            // Delete or swap lines.
            let ls = lines(x);
            if ls.len() >= 2 {
                let i = rng.random_range(0..ls.len());
                let j = rng.random_range(0..ls.len());
                let (a, b) = ls[i.min(j)];
                let (c, d) = ls[i.max(j)];
                if rng.random_bool(0.5) || i == j {
                    x.drain(a..b);
                } else {
                    let mut out = x[..a].to_vec();
                    out.extend_from_slice(&x[c..d]);
                    out.extend_from_slice(&x[b..c]);
                    out.extend_from_slice(&x[a..b]);
                    out.extend_from_slice(&x[d..]);
                    *x = out;
                }
            }
        }
        14 => {
            // Rename: one quoted string becomes another (duplicate names, cycles,
            // self-loops, unknown references).
            let qs = quoted(x);
            if qs.len() >= 2 {
                let from = *pick(rng, &qs);
                let to = *pick(rng, &qs);
                let v = x[from.0..from.1].to_vec();
                splice_in(x, to, &v);
            }
        }
        15 => x.truncate(pos(rng, len)),
        16 => {
            let at = if rng.random_bool(0.8) {
                0
            } else {
                pos(rng, len)
            };
            splice_in(x, (at, at), "\u{feff}".as_bytes());
        }
        17 => {
            // Line ends: LF -> CRLF, CRLF -> LF, or LF -> lone CR.
            let mut out = Vec::with_capacity(len + len / 16);
            let mode = rng.random_range(0..3);
            for &c in x.iter() {
                match (mode, c) {
                    (0, b'\n') => out.extend_from_slice(b"\r\n"),
                    (1, b'\r') => {}
                    (2, b'\n') => out.push(b'\r'),
                    _ => out.push(c),
                }
            }
            *x = out;
        }
        18 => {
            // Deep nesting.
            let n = rng.random_range(2..3000usize);
            let (o, c): (&[u8], &[u8]) = *pick(
                rng,
                &[
                    (&b"["[..], &b"]"[..]),
                    (b"{\"a\":", b"}"),
                    (b"<a>", b"</a>"),
                    (b"\"", b"\""),
                ],
            );
            let at = pos(rng, len);
            let mut ins = o.repeat(n);
            ins.extend(c.repeat(n));
            splice_in(x, (at, at), &ins);
        }
        _ => {
            // A random ASCII or UTF-8 chunk.
            let n = rng.random_range(1..16usize);
            let s: String = (0..n)
                .map(|_| {
                    if rng.random_bool(0.9) {
                        rng.random_range(0x20u8..0x7f) as char
                    } else {
                        *pick(rng, &['é', 'ß', '\u{2028}', '\u{ffff}', '😀', '\u{0}'])
                    }
                })
                .collect();
            let at = pos(rng, len);
            splice_in(x, (at, at), s.as_bytes());
        }
    }
}

/// 1 to 4 stacked mutations of `parent`, at most `max_len` bytes.
pub fn mutate(
    rng: &mut ChaCha8Rng,
    parent: &[u8],
    other: &[u8],
    dict: &[&str],
    max_len: usize,
) -> Vec<u8> {
    let mut x = parent.to_vec();
    let n = 1 + rng.random_range(0..4u32).min(rng.random_range(0..4u32));
    for _ in 0..n {
        mutate_once(rng, &mut x, other, dict);
        x.truncate(max_len);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn spans_found() {
        assert_eq!(numbers(b"a 1.5e-3,-2 x9"), vec![(2, 8), (9, 11), (13, 14)]);
        assert_eq!(quoted(b"<a b='x' c=\"yz\"/>"), vec![(6, 7), (12, 14)]);
        assert_eq!(lines(b"a\nb\r\nc"), vec![(0, 2), (2, 5), (5, 6)]);
    }
}
