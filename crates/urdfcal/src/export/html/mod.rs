//! The HTML reports: one self-contained file a person opens in a browser to see what a
//! calibration (or a comparison, a study, the demo) did and whether to trust it.
//!
//! Rules of the page: everything is inline (the style sheet; the charts as inline SVG
//! drawn by `urdfcal-plot`); no script, no font, no image file, no URL (the SVGs'
//! namespace declaration is dropped: an HTML parser needs none), so the file opens
//! offline, from a USB stick. Every text that comes from the data (file names, joint
//! and parameter names, messages) is escaped (`& < > " '`). The JSON report stays SI;
//! the page shows lengths in mm, angles in mrad (sweep angles in degrees), and says so
//! in every header.
//!
//! [`calibration_html`] builds, from the [`crate::calibrate::report::CalibrationReport`]
//! (the data of the JSON report and of the Markdown summary) and the per-pose
//! [`Evidence`]:
//! 1. a one-line verdict (the Markdown summary's [`crate::export::verdict_line`]: usable
//!    or not, the mean error before and after against the noise floor `2σ√(2/π)` and
//!    the estimation bound, every warning), coloured green (usable), amber (usable with
//!    warnings) or red (not usable), with the key figures as tiles;
//! 2. the error table (mean / max / std before and after, per pose set), the error per
//!    validation pose before and after (the paper's Fig. 6/7), box plots of the error
//!    distributions, and the residuals per axis (x, y, z) by label (per target when
//!    there are several);
//! 3. the parameter table: every estimated parameter (nominal, estimate, change,
//!    standard error) and every parameter the analysis fixed, with why;
//! 4. the identifiability analysis in words (candidates, rank against the model's
//!    structural rank, condition number, poorly determined parameters), the
//!    Levenberg–Marquardt summary and σ stated against a posteriori;
//! 5. the filter's estimate of each parameter over its steps (Fig. 5) where a filter ran;
//! 6. the sweeps' plane and circle fits per joint (Table 2) where there were sweeps;
//! 7. the cross-validated model choice (`--select cv`) where it ran;
//! 8. joint compliance when the caller supplies it ([`Evidence::compliance`]).
//!
//! [`comparison_html`] shows every method's validation error (table with the noise
//! floor and both bounds, box plot per method, error per pose for the nominal model,
//! the paper's filter, least squares and the best method), the filter history, the
//! plane fits, the best method's parameters, and with several trials the study table.
//! [`study_html`] shows a study: median and 5–95 % band of each method's mean
//! validation error over the trials, and their box plot ([`study_markdown`]: the same
//! verdict and table as Markdown, for `study --markdown`). [`effects_table_html`] (and
//! [`effects_table_markdown`]) shows the twin's table of what each effect costs.
//!
//! Everything here returns a `String`; writing files is the caller's job.

mod calibration;
mod comparison;
mod effects;
mod evidence;
mod page;
mod study;

pub use calibration::calibration_html;
pub use comparison::{comparison_html, ComparisonPage};
pub use effects::{effects_table_html, effects_table_markdown, EffectsTable};
pub use evidence::{ComplianceRow, Evidence, SetErrors};
pub use page::esc;
pub use study::{study_html, study_markdown, study_verdict_line, StudyPage};
