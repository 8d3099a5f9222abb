//! A minimal SVG text writer: XML escaping, compact numbers and a few element helpers.
//!
//! Every coordinate is written with at most two decimals and trailing zeros trimmed
//! (`12.5`, not `12.500000`), which keeps files small and diffs readable.

use std::fmt::Write as _;

/// Font stack used by every chart (sans-serif, available in all browsers).
pub(crate) const FONT_FAMILY: &str = "Helvetica, Arial, 'DejaVu Sans', sans-serif";

/// Formats a number with at most two decimals, trailing zeros trimmed; non-finite
/// values become `0` so that the output stays valid SVG.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let mut s = format!("{v:.2}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".to_owned();
    }
    s
}

/// Escapes text for XML character data and attribute values (`& < > " '`), and drops
/// the control characters XML 1.0 does not allow.
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(' '),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// Rough width of `text` in pixels at `font_size` (sans-serif averages 0.55–0.64 em
/// per character between Helvetica and DejaVu Sans; this errs wide). Used only for layout (margins, legend boxes).
pub(crate) fn text_width(text: &str, font_size: f64) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'l' | 'j' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | ' ' => 0.3,
            'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '-' => 0.4,
            'm' | 'w' | 'M' | 'W' | '%' | '@' => 0.85,
            c if c.is_ascii_uppercase() => 0.7,
            _ => 0.6,
        })
        .sum();
    em * font_size
}

/// Horizontal text anchor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

impl Anchor {
    fn as_str(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// Text style for [`Svg::text`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct TextStyle<'a> {
    pub size: f64,
    pub anchor: Anchor,
    pub fill: &'a str,
    pub bold: bool,
    pub class: &'a str,
    /// Rotation in degrees about the anchor point (0 = none).
    pub rotate: f64,
    /// A white outline behind the glyphs, so the text stays readable over lines.
    pub halo: bool,
}

impl<'a> TextStyle<'a> {
    pub fn new(size: f64, anchor: Anchor, class: &'a str) -> Self {
        TextStyle {
            size,
            anchor,
            fill: "#222222",
            bold: false,
            class,
            rotate: 0.0,
            halo: false,
        }
    }
    pub fn fill(mut self, fill: &'a str) -> Self {
        self.fill = fill;
        self
    }
    pub fn bold(mut self) -> Self {
        self.bold = true;
        self
    }
    pub fn rotate(mut self, degrees: f64) -> Self {
        self.rotate = degrees;
        self
    }
    pub fn halo(mut self) -> Self {
        self.halo = true;
        self
    }
}

/// Stroke style for lines, polylines and outlines.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stroke<'a> {
    pub color: &'a str,
    pub width: f64,
    pub dash: Option<&'a str>,
}

impl<'a> Stroke<'a> {
    pub fn new(color: &'a str, width: f64) -> Self {
        Stroke {
            color,
            width,
            dash: None,
        }
    }
    pub fn dash(mut self, dash: &'a str) -> Self {
        self.dash = Some(dash);
        self
    }
    fn attrs(&self) -> String {
        let mut s = format!(
            r#"stroke="{}" stroke-width="{}""#,
            escape_xml(self.color),
            fmt_num(self.width)
        );
        if let Some(d) = self.dash {
            let _ = write!(s, r#" stroke-dasharray="{}""#, escape_xml(d));
        }
        s
    }
}

/// An SVG document (or fragment) being written.
#[derive(Debug, Default)]
pub(crate) struct Svg {
    buf: String,
}

impl Svg {
    pub fn new() -> Self {
        Svg { buf: String::new() }
    }

    /// Appends raw, already valid SVG text.
    pub fn raw(&mut self, s: &str) {
        self.buf.push_str(s);
    }

    pub fn open_group(&mut self, attrs: &str) {
        if attrs.is_empty() {
            self.buf.push_str("<g>\n");
        } else {
            let _ = writeln!(self.buf, "<g {attrs}>");
        }
    }

    pub fn close_group(&mut self) {
        self.buf.push_str("</g>\n");
    }

    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: Stroke, class: &str) {
        let _ = writeln!(
            self.buf,
            r#"<line class="{}" x1="{}" y1="{}" x2="{}" y2="{}" {}/>"#,
            class,
            fmt_num(x1),
            fmt_num(y1),
            fmt_num(x2),
            fmt_num(y2),
            stroke.attrs()
        );
    }

    /// A rectangle; `fill` may be `"none"`, `stroke` may be absent.
    #[allow(clippy::too_many_arguments)]
    pub fn rect(
        &mut self,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: &str,
        fill_opacity: Option<f64>,
        stroke: Option<Stroke>,
        class: &str,
    ) {
        let _ = write!(
            self.buf,
            r#"<rect class="{}" x="{}" y="{}" width="{}" height="{}" fill="{}""#,
            class,
            fmt_num(x),
            fmt_num(y),
            fmt_num(w.max(0.0)),
            fmt_num(h.max(0.0)),
            escape_xml(fill)
        );
        if let Some(o) = fill_opacity {
            let _ = write!(self.buf, r#" fill-opacity="{}""#, fmt_num(o));
        }
        if let Some(s) = stroke {
            let _ = write!(self.buf, " {}", s.attrs());
        }
        self.buf.push_str("/>\n");
    }

    /// An open polyline through pixel points.
    pub fn polyline(&mut self, pts: &[(f64, f64)], stroke: Stroke, class: &str) {
        let mut p = String::with_capacity(pts.len() * 12);
        for (i, &(x, y)) in pts.iter().enumerate() {
            if i > 0 {
                p.push(' ');
            }
            let _ = write!(p, "{},{}", fmt_num(x), fmt_num(y));
        }
        let _ = writeln!(
            self.buf,
            r#"<polyline class="{}" points="{}" fill="none" {} stroke-linejoin="round" stroke-linecap="round"/>"#,
            class,
            p,
            stroke.attrs()
        );
    }

    /// A path with the given `d` and fill.
    pub fn path(&mut self, d: &str, fill: &str, stroke: Option<Stroke>, class: &str) {
        let _ = write!(
            self.buf,
            r#"<path class="{}" d="{}" fill="{}""#,
            class,
            d,
            escape_xml(fill)
        );
        if let Some(s) = stroke {
            let _ = write!(self.buf, " {}", s.attrs());
        }
        self.buf.push_str("/>\n");
    }

    pub fn text(&mut self, x: f64, y: f64, content: &str, style: TextStyle) {
        let _ = write!(
            self.buf,
            r#"<text class="{}" x="{}" y="{}" font-size="{}" text-anchor="{}" fill="{}""#,
            style.class,
            fmt_num(x),
            fmt_num(y),
            fmt_num(style.size),
            style.anchor.as_str(),
            escape_xml(style.fill)
        );
        if style.bold {
            self.buf.push_str(r#" font-weight="bold""#);
        }
        if style.halo {
            self.buf.push_str(
                r#" stroke="white" stroke-width="3" stroke-linejoin="round" paint-order="stroke""#,
            );
        }
        if style.rotate != 0.0 {
            let _ = write!(
                self.buf,
                r#" transform="rotate({} {} {})""#,
                fmt_num(style.rotate),
                fmt_num(x),
                fmt_num(y)
            );
        }
        let _ = writeln!(self.buf, ">{}</text>", escape_xml(content));
    }

    pub fn into_string(self) -> String {
        self.buf
    }

    pub fn as_str(&self) -> &str {
        &self.buf
    }
}

/// Wraps a body in a standalone `<svg>` root of the given size with a white background.
pub(crate) fn document(width: f64, height: f64, body: &str) -> String {
    let mut s = String::with_capacity(body.len() + 400);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FONT_FAMILY}">"#,
        w = fmt_num(width),
        h = fmt_num(height),
    );
    let _ = writeln!(
        s,
        r#"<rect class="background" x="0" y="0" width="{}" height="{}" fill="white"/>"#,
        fmt_num(width),
        fmt_num(height)
    );
    s.push_str(body);
    s.push_str("</svg>\n");
    s
}

/// FNV-1a hash of `s`, used to derive element ids (clip paths) that stay unique when
/// several charts are inlined in one HTML page.
pub(crate) fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_at_most_two_decimals_and_no_trailing_zeros() {
        assert_eq!(fmt_num(12.0), "12");
        assert_eq!(fmt_num(12.5), "12.5");
        assert_eq!(fmt_num(1.23456), "1.23");
        assert_eq!(fmt_num(-0.001), "0");
        assert_eq!(fmt_num(-1.005e3), "-1005");
        assert_eq!(fmt_num(f64::NAN), "0");
        assert_eq!(fmt_num(f64::INFINITY), "0");
    }

    #[test]
    fn escaping_covers_the_five_xml_entities_and_drops_control_characters() {
        assert_eq!(
            escape_xml(r#"a<b & "c" 'd'>"#),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(escape_xml("x\u{1}y\nz"), "xy z");
        assert_eq!(escape_xml("σ = 1 mm, 5–95 %"), "σ = 1 mm, 5–95 %");
    }

    #[test]
    fn text_width_grows_with_length_and_size() {
        assert!(text_width("12345", 12.0) > text_width("123", 12.0));
        assert!((text_width("0000", 10.0) * 2.0 - text_width("0000", 20.0)).abs() < 1e-12);
    }
}
