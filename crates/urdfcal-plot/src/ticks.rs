//! "Nice" axis ticks (1-2-5 steps) and axis ranges.
//!
//! For a span `s` and a wanted number of intervals `n`, the raw step `s/n` is written
//! `f·10^k` with `1 ≤ f < 10` and rounded to the nearest of 1, 2, 5, 10 (thresholds
//! 1.5, 3, 7: Heckbert, *Nice numbers for graph labels*, Graphics Gems 1990). Ticks are
//! the multiples `i·step` (computed from the integer `i`, so no drift accumulates).
//! A *loose* axis widens the range to the enclosing multiples (range `[0, 23.2]` with 5
//! intervals gives step 5 and ticks 0, 5, …, 25); an *inner* axis keeps the range and
//! labels the multiples inside it.
//!
//! Labels share one number of decimals, `max(0, −⌊log₁₀ step⌋)`, so a column of tick
//! labels lines up (`0.0, 0.5, 1.0`); magnitudes ≥ 10⁶ or steps < 10⁻⁴ switch to
//! exponent notation (`1.5e6`).

/// Ticks of one axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Ticks {
    /// Lower end of the axis range.
    pub lo: f64,
    /// Upper end of the axis range.
    pub hi: f64,
    /// Distance between ticks (1, 2 or 5 times a power of ten).
    pub step: f64,
    /// Tick values in increasing order, all within `[lo, hi]`.
    pub values: Vec<f64>,
}

/// How an axis range is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub enum AxisRange {
    /// Data extent, padded by 4 % of the span on each side (never across zero when the
    /// data are all on one side of it) and widened to the enclosing ticks.
    #[default]
    Auto,
    /// Exactly the data extent; ticks at the multiples inside it.
    Tight,
    /// Exactly `[lo, hi]` (data outside are clipped). An invalid pair (non-finite, or
    /// `lo >= hi`) falls back to [`AxisRange::Auto`].
    Fixed(f64, f64),
}

/// The 1-2-5 step closest to `span / intervals` (1 for degenerate input).
pub fn nice_step(span: f64, intervals: usize) -> f64 {
    let raw = span.abs() / intervals.max(1) as f64;
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Orders and sanitises a range: non-finite ends (or a span too wide for `f64`) become
/// `[0, 1]`, reversed ends are swapped, and a (numerically) empty range is widened by
/// 5 % of its value (±1 at 0).
fn sane_range(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() || !(hi - lo).is_finite() || (hi - lo).abs() > 1e300 {
        return (0.0, 1.0);
    }
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= 1e-12 * scale || hi - lo < f64::MIN_POSITIVE * 1e3 {
        let mid = 0.5 * (lo + hi);
        let h = if mid != 0.0 { 0.05 * mid.abs() } else { 1.0 };
        return (mid - h, mid + h);
    }
    (lo, hi)
}

fn ticks_with(lo: f64, hi: f64, intervals: usize, loose: bool, integer: bool) -> Ticks {
    let (lo, hi) = sane_range(lo, hi);
    let mut step = nice_step(hi - lo, intervals);
    if integer && step < 1.0 {
        step = 1.0;
    }
    // Never more than ~100 ticks, whatever the caller asked for.
    while (hi - lo) / step > 100.0 {
        step = nice_step(hi - lo, 10).max(step * 2.0);
    }
    let eps = 1e-9;
    let (lo, hi) = if loose {
        (
            (lo / step + eps).floor() * step,
            (hi / step - eps).ceil() * step,
        )
    } else {
        (lo, hi)
    };
    let first = (lo / step - eps).ceil() as i64;
    let last = (hi / step + eps).floor() as i64;
    let values = (first..=last)
        .take(201)
        .map(|i| {
            let v = i as f64 * step;
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect();
    Ticks {
        lo,
        hi,
        step,
        values,
    }
}

/// Loose ticks: the range widened to the enclosing multiples of a nice step chosen for
/// about `intervals` intervals.
///
/// ```
/// use urdfcal_plot::loose_ticks;
/// let t = loose_ticks(0.0, 23.2, 5);
/// assert_eq!(t.values, vec![0.0, 5.0, 10.0, 15.0, 20.0, 25.0]);
/// assert_eq!((t.lo, t.hi), (0.0, 25.0));
/// ```
pub fn loose_ticks(lo: f64, hi: f64, intervals: usize) -> Ticks {
    ticks_with(lo, hi, intervals, true, false)
}

/// Inner ticks: the range kept as given, ticks at the nice multiples inside it.
pub fn inner_ticks(lo: f64, hi: f64, intervals: usize) -> Ticks {
    ticks_with(lo, hi, intervals, false, false)
}

/// Labels for tick values spaced `step` apart, all with the same number of decimals.
pub fn tick_labels(values: &[f64], step: f64) -> Vec<String> {
    let step = if step.is_finite() && step > 0.0 {
        step
    } else {
        1.0
    };
    let max_abs = values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let step_exp = (step.log10() + 1e-9).floor();
    if max_abs >= 1e6 || step < 1e-4 {
        let top_exp = if max_abs > 0.0 {
            max_abs.log10().floor()
        } else {
            step_exp
        };
        let prec = (top_exp - step_exp).clamp(0.0, 6.0) as usize;
        return values
            .iter()
            .map(|&v| {
                if v.abs() < step * 1e-6 {
                    return "0".to_owned();
                }
                format!("{v:.prec$e}")
            })
            .collect();
    }
    let decimals = (-step_exp).max(0.0) as usize;
    values
        .iter()
        .map(|&v| {
            let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
            let s = format!("{v:.decimals$}");
            // "-0.0" can still appear for tiny negatives after rounding.
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_owned()
            } else {
                s
            }
        })
        .collect()
}

/// A resolved axis: range, ticks and their labels.
#[derive(Clone, Debug)]
pub(crate) struct Scale {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
    pub labels: Vec<String>,
}

/// What the chart knows about one numeric axis.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct AxisSpec {
    pub range: AxisRange,
    /// Keep 0 inside an automatic range (errors, counts).
    pub include_zero: bool,
    /// Only integer ticks (pose indices, filter steps).
    pub integer: bool,
}

/// Min and max of the finite values, `None` if there are none.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((a, b)) => Some((a.min(v), b.max(v))),
        })
}

impl Scale {
    /// Resolves an axis from the data extent (`None`: no data, range `[0, 1]`).
    pub fn resolve(spec: AxisSpec, extent: Option<(f64, f64)>, intervals: usize) -> Scale {
        let t = match spec.range {
            AxisRange::Fixed(a, b) if a.is_finite() && b.is_finite() && a < b => {
                ticks_with(a, b, intervals, false, spec.integer)
            }
            _ if extent.is_none() => ticks_with(0.0, 1.0, intervals, false, spec.integer),
            range => {
                let (mut lo, mut hi) = extent.unwrap_or((0.0, 1.0));
                if spec.include_zero {
                    lo = lo.min(0.0);
                    hi = hi.max(0.0);
                }
                let (l2, h2) = sane_range(lo, hi);
                // Widening an empty range must not cross zero when the data do not
                // (all zeros: [0, 1] when zero is wanted, else around it).
                if lo >= 0.0 && l2 < 0.0 && (lo > 0.0 || spec.include_zero) {
                    (lo, hi) = (0.0, h2);
                } else if hi <= 0.0 && h2 > 0.0 && hi < 0.0 {
                    (lo, hi) = (l2, 0.0);
                } else {
                    (lo, hi) = (l2, h2);
                }
                if matches!(range, AxisRange::Tight) {
                    ticks_with(lo, hi, intervals, false, spec.integer)
                } else {
                    let pad = 0.04 * (hi - lo);
                    let pl = if lo >= 0.0 && lo - pad < 0.0 {
                        0.0
                    } else {
                        lo - pad
                    };
                    let ph = if hi <= 0.0 && hi + pad > 0.0 {
                        0.0
                    } else {
                        hi + pad
                    };
                    ticks_with(pl, ph, intervals, true, spec.integer)
                }
            }
        };
        let labels = tick_labels(&t.values, t.step);
        Scale {
            lo: t.lo,
            hi: t.hi,
            ticks: t.values,
            labels,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn is_nice(step: f64) -> bool {
        let mag = 10f64.powf(step.log10().floor());
        let f = step / mag;
        [1.0, 2.0, 5.0, 10.0].iter().any(|n| (f - n).abs() < 1e-9)
    }

    #[test]
    fn range_0_to_23_2_gives_steps_of_five_up_to_25() {
        let t = loose_ticks(0.0, 23.2, 5);
        assert_eq!(t.step, 5.0);
        assert_eq!(t.values, vec![0.0, 5.0, 10.0, 15.0, 20.0, 25.0]);
        assert_eq!(
            tick_labels(&t.values, t.step),
            ["0", "5", "10", "15", "20", "25"]
        );
    }

    #[test]
    fn steps_are_1_2_5_times_a_power_of_ten_for_many_ranges() {
        for (k, &(lo, hi)) in [
            (0.0, 1.0),
            (-3.7, 12.9),
            (0.0981, 0.1024),
            (1e5, 3.3e5),
            (-1e-3, 1e-3),
            (7.0, 7.4),
            (0.0, 60.18),
        ]
        .iter()
        .enumerate()
        {
            for n in 2..10 {
                let t = loose_ticks(lo, hi, n);
                assert!(is_nice(t.step), "case {k}, n {n}: step {}", t.step);
                assert!(
                    t.lo <= lo && t.hi >= hi,
                    "case {k}: loose range covers data"
                );
                assert!(t.values.len() >= 2);
                // Every tick is an integer multiple of the step.
                for v in &t.values {
                    let r = v / t.step;
                    assert!((r - r.round()).abs() < 1e-6, "{v} / {}", t.step);
                }
                // About n intervals: within a factor ~2.5 either way.
                let intervals = (t.hi - t.lo) / t.step;
                assert!(intervals >= n as f64 / 2.6 && intervals <= n as f64 * 2.6 + 2.0);
            }
        }
    }

    #[test]
    fn heckbert_rounding_thresholds() {
        assert_eq!(nice_step(10.0, 10), 1.0);
        assert_eq!(nice_step(14.9, 10), 1.0);
        assert_eq!(nice_step(15.1, 10), 2.0);
        assert_eq!(nice_step(29.0, 10), 2.0);
        assert_eq!(nice_step(31.0, 10), 5.0);
        assert_eq!(nice_step(69.0, 10), 5.0);
        assert_eq!(nice_step(71.0, 10), 10.0);
        assert!((nice_step(0.0042, 4) - 0.001).abs() < 1e-15);
        assert_eq!(nice_step(0.0, 5), 1.0);
        assert_eq!(nice_step(f64::NAN, 5), 1.0);
    }

    #[test]
    fn inner_ticks_keep_the_range() {
        let t = inner_ticks(1.0, 150.0, 6);
        assert_eq!((t.lo, t.hi), (1.0, 150.0));
        assert_eq!(t.step, 20.0);
        assert_eq!(t.values.first(), Some(&20.0));
        assert_eq!(t.values.last(), Some(&140.0));
    }

    #[test]
    fn labels_share_decimals_and_avoid_negative_zero() {
        let t = loose_ticks(-0.3, 0.7, 5);
        let l = tick_labels(&t.values, t.step);
        assert_eq!(l, ["-0.4", "-0.2", "0.0", "0.2", "0.4", "0.6", "0.8"]);
        let t = loose_ticks(0.0981, 0.1024, 4);
        assert_eq!(t.step, 0.001);
        assert_eq!(
            tick_labels(&t.values, t.step),
            ["0.098", "0.099", "0.100", "0.101", "0.102", "0.103"]
        );
        assert_eq!(tick_labels(&[-1e-17, 1.0], 0.5), ["0.0", "1.0"]);
    }

    #[test]
    fn huge_and_tiny_magnitudes_use_exponents() {
        let t = loose_ticks(0.0, 3.2e7, 4);
        assert_eq!(t.step, 1e7);
        assert_eq!(
            tick_labels(&t.values, t.step),
            ["0", "1e7", "2e7", "3e7", "4e7"]
        );
        let l = tick_labels(&[1.5e6, 2.0e6], 5e5);
        assert_eq!(l, ["1.5e6", "2.0e6"]);
        let t = loose_ticks(0.0, 3e-5, 3);
        assert_eq!(
            tick_labels(&t.values, t.step),
            ["0", "1e-5", "2e-5", "3e-5"]
        );
    }

    #[test]
    fn degenerate_ranges_do_not_panic() {
        let t = loose_ticks(5.0, 5.0, 5);
        assert!(t.lo < 5.0 && t.hi > 5.0);
        let t = loose_ticks(0.0, 0.0, 5);
        assert!(t.lo <= -1.0 && t.hi >= 1.0);
        let t = loose_ticks(f64::NAN, 3.0, 5);
        assert_eq!((t.lo, t.hi), (0.0, 1.0));
        let t = loose_ticks(3.0, 1.0, 5);
        assert!(t.lo <= 1.0 && t.hi >= 3.0);
        let t = loose_ticks(1e20, 1e20, 5);
        assert!(!t.values.is_empty() && t.values.len() < 100);
        let t = loose_ticks(0.0, 1.0, 100_000);
        assert!(t.values.len() <= 102);
        let t = loose_ticks(-1e308, 1e308, 5);
        assert!(t.values.iter().all(|v| v.is_finite()) && t.step.is_finite());
        let t = loose_ticks(f64::MAX * 0.9, f64::MAX, 5);
        assert!(t.values.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn auto_scale_keeps_zero_and_pads_without_crossing_it() {
        let s = Scale::resolve(
            AxisSpec {
                include_zero: true,
                ..Default::default()
            },
            Some((2.1, 23.2)),
            5,
        );
        assert_eq!((s.lo, s.hi), (0.0, 25.0));
        // Positive data near zero: padding stops at 0.
        let s = Scale::resolve(AxisSpec::default(), Some((0.2, 9.9)), 5);
        assert_eq!(s.lo, 0.0);
        // All values equal: a range around them, not across zero.
        let s = Scale::resolve(AxisSpec::default(), Some((4.0, 4.0)), 5);
        assert!(s.lo < 4.0 && s.hi > 4.0 && s.lo >= 0.0);
        let s = Scale::resolve(
            AxisSpec {
                include_zero: true,
                ..Default::default()
            },
            Some((0.0, 0.0)),
            5,
        );
        assert_eq!(s.lo, 0.0);
        assert!(s.hi > 0.0);
        // All zeros without the zero constraint: centred on 0.
        let s = Scale::resolve(AxisSpec::default(), Some((0.0, 0.0)), 4);
        assert!(s.lo < 0.0 && s.hi > 0.0 && (s.lo + s.hi).abs() < 1e-12);
        // No data: [0, 1].
        let s = Scale::resolve(AxisSpec::default(), None, 5);
        assert_eq!((s.lo, s.hi), (0.0, 1.0));
    }

    #[test]
    fn fixed_tight_and_integer_axes() {
        let s = Scale::resolve(
            AxisSpec {
                range: AxisRange::Fixed(-2.0, 2.0),
                ..Default::default()
            },
            Some((0.0, 100.0)),
            4,
        );
        assert_eq!((s.lo, s.hi), (-2.0, 2.0));
        assert_eq!(s.ticks, vec![-2.0, -1.0, 0.0, 1.0, 2.0]);
        // Invalid fixed range falls back to auto.
        let s = Scale::resolve(
            AxisSpec {
                range: AxisRange::Fixed(3.0, 1.0),
                ..Default::default()
            },
            Some((0.0, 23.2)),
            5,
        );
        assert_eq!((s.lo, s.hi), (0.0, 25.0));
        let s = Scale::resolve(
            AxisSpec {
                range: AxisRange::Tight,
                integer: true,
                ..Default::default()
            },
            Some((1.0, 3.0)),
            10,
        );
        assert_eq!((s.lo, s.hi), (1.0, 3.0));
        assert_eq!(s.labels, ["1", "2", "3"]);
        assert_eq!(
            extent([f64::NAN, 2.0, -1.0, f64::INFINITY]),
            Some((-1.0, 2.0))
        );
        assert_eq!(extent([f64::NAN]), None);
    }
}
