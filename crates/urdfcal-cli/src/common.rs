//! What every command shares: loading the robot, choosing the chain, errors.

use std::path::{Path, PathBuf};
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

/// A failure with its exit code: 2 for bad input or usage, 1 for an internal failure.
#[derive(Debug)]
pub enum CliError {
    Input {
        message: String,
        hint: Option<String>,
    },
    Internal(anyhow::Error),
}

impl CliError {
    pub fn input(message: impl std::fmt::Display) -> CliError {
        CliError::Input {
            message: message.to_string(),
            hint: None,
        }
    }
    pub fn with_hint(message: impl std::fmt::Display, hint: impl std::fmt::Display) -> CliError {
        CliError::Input {
            message: message.to_string(),
            hint: Some(hint.to_string()),
        }
    }
    /// Prints the error on stderr and returns the exit code.
    pub fn report(&self) -> i32 {
        match self {
            CliError::Input { message, hint } => {
                eprintln!("error: {message}");
                if let Some(h) = hint {
                    eprintln!("hint: {h}");
                }
                2
            }
            CliError::Internal(e) => {
                eprintln!("internal error: {e:#}");
                eprintln!("hint: this is a bug in urdfcal; please report it with the command line");
                1
            }
        }
    }
}

impl From<anyhow::Error> for CliError {
    fn from(e: anyhow::Error) -> Self {
        CliError::Internal(e)
    }
}

macro_rules! input_error {
    ($($t:ty),*) => {$(
        impl From<$t> for CliError {
            fn from(e: $t) -> Self { CliError::input(e) }
        }
    )*};
}
input_error!(
    urdfcal::urdf::UrdfError,
    urdfcal::model::ChainError,
    urdfcal::sim::SimError,
    urdfcal::axis::SweepError
);

impl From<urdfcal::CalibError> for CliError {
    /// Bad input exits 2; a numerical failure inside urdfcal exits 1 and asks for a
    /// report ([`urdfcal::CalibError::kind`]).
    fn from(e: urdfcal::CalibError) -> Self {
        match e.kind() {
            urdfcal::ErrorKind::Input => CliError::input(e),
            urdfcal::ErrorKind::Internal => CliError::Internal(anyhow::Error::new(e)),
        }
    }
}

/// A clap value parser for a library option enum: its spellings (`name`) with a line
/// of help each (`help`), parsed by its `FromStr`.
pub fn choices<T>(
    all: &[T],
    name: fn(T) -> &'static str,
    help: fn(T) -> &'static str,
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: Copy + std::str::FromStr + Send + Sync + 'static,
    T::Err: std::fmt::Debug,
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let values: Vec<PossibleValue> = all
        .iter()
        .map(|&v| PossibleValue::new(name(v)).help(help(v)))
        .collect();
    PossibleValuesParser::new(values).map(|s: String| {
        s.parse::<T>()
            .expect("clap only passes one of the listed spellings")
    })
}

impl From<urdfcal::data::DataError> for CliError {
    /// A missing column's or a bad cell's hint (which columns the header must name, how
    /// to convert millimetres) goes on its own `hint:` line instead of in parentheses
    /// after the message.
    fn from(e: urdfcal::data::DataError) -> Self {
        match e {
            urdfcal::data::DataError::MissingColumn {
                file,
                column,
                hint: Some(hint),
            } => CliError::with_hint(format!("{file}: missing column '{column}'"), hint),
            urdfcal::data::DataError::BadCell {
                file,
                line,
                column,
                message,
                hint: Some(hint),
            } => CliError::with_hint(format!("{file}:{line}: column '{column}': {message}"), hint),
            e => CliError::input(e),
        }
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;

/// `--urdf`, `--base`, `--tip`, `--tool`: which robot and which chain.
#[derive(clap::Args, Debug, Clone)]
pub struct RobotArgs {
    /// URDF file (expand xacro first). Default: the embedded Baxter.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// Base link of the chain. Default: `base` for the embedded Baxter, else the root link.
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Tip link of the chain. Default: `left_hand_link` for the embedded Baxter, else the
    /// only leaf link below the base.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
}

/// `--tool X,Y,Z`.
#[derive(clap::Args, Debug, Clone)]
pub struct ToolArgs {
    /// Tool point in the tip link frame, metres, e.g. `0.003,0.004,0.162` or
    /// `-0.01,0,0.1`. Default: 0,0,0.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub tool: Option<[f64; 3]>,
}

impl ToolArgs {
    pub fn point(&self) -> nalgebra::Vector3<f64> {
        let t = self.tool.unwrap_or([0.0; 3]);
        nalgebra::Vector3::new(t[0], t[1], t[2])
    }
}

pub fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three numbers separated by commas, got '{s}'"
        ));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("'{p}' is not a finite number"))?;
    }
    Ok(v)
}

/// The URDF and the chain the user asked for.
pub struct Robot {
    pub urdf: Urdf,
    pub chain: Chain,
}

impl RobotArgs {
    pub fn is_embedded(&self) -> bool {
        self.urdf.is_none()
    }

    pub fn load_urdf(&self) -> CliResult<Urdf> {
        match &self.urdf {
            None => Ok(Urdf::baxter()),
            Some(p) => Ok(Urdf::from_file(p)?),
        }
    }

    pub fn load(&self) -> CliResult<Robot> {
        let urdf = self.load_urdf()?;
        let (base, tip) = self.chain_ends(&urdf)?;
        let chain = Chain::new(&urdf, &base, &tip).map_err(|e| chain_error(&urdf, &base, e))?;
        Ok(Robot { urdf, chain })
    }

    /// The base and tip links: given, or the defaults.
    pub fn chain_ends(&self, urdf: &Urdf) -> CliResult<(String, String)> {
        let base = match (&self.base, self.is_embedded()) {
            (Some(b), _) => b.clone(),
            (None, true) => urdfcal::model::BAXTER_LEFT_BASE.to_string(),
            (None, false) => {
                let roots = urdf.root_links();
                match roots.as_slice() {
                    [r] => r.to_string(),
                    _ => {
                        return Err(CliError::with_hint(
                            format!(
                                "{}: has {} root links: {}",
                                urdf.file_name,
                                roots.len(),
                                roots.join(", ")
                            ),
                            "choose the chain's base with --base LINK",
                        ))
                    }
                }
            }
        };
        let tip = match (&self.tip, self.is_embedded()) {
            (Some(t), _) => t.clone(),
            (None, true) => urdfcal::model::BAXTER_LEFT_TIP.to_string(),
            (None, false) => {
                let leaves = urdf.leaves_below(&base);
                match leaves.as_slice() {
                    [l] => l.clone(),
                    _ => {
                        return Err(CliError::with_hint(
                            format!(
                                "{}: {} leaf links below '{base}': {}",
                                urdf.file_name,
                                leaves.len(),
                                leaves.join(", ")
                            ),
                            "choose the chain's tip with --tip LINK",
                        ))
                    }
                }
            }
        };
        Ok((base, tip))
    }
}

/// At most this many link names are listed in a hint.
const MAX_LISTED: usize = 25;

/// `'a', 'b', ...` with at most [`MAX_LISTED`] names and "and N more".
fn name_list<S: AsRef<str>>(names: &[S]) -> String {
    let shown: Vec<String> = names
        .iter()
        .take(MAX_LISTED)
        .map(|s| format!("'{}'", s.as_ref()))
        .collect();
    let more = names.len().saturating_sub(MAX_LISTED);
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

/// A chain error with a `hint:` line saying how to choose the chain: the links
/// reachable from the base for an unknown tip (the model's message gives only similar
/// names), the root links for an unknown base, a swap for a tip above the base.
fn chain_error(urdf: &Urdf, base: &str, e: urdfcal::model::ChainError) -> CliError {
    use urdfcal::model::ChainError;
    let below = || urdf.descendants(base);
    let hint = match &e {
        ChainError::UnknownLink { role: "base", .. } => Some(format!(
            "choose --base among the links of {}; root link(s): {}",
            urdf.file_name,
            name_list(&urdf.root_links())
        )),
        ChainError::UnknownLink { .. } => Some(match below().as_slice() {
            [] => format!("no link hangs below the base '{base}': choose another --base"),
            links => format!(
                "choose --tip among the links reachable from '{base}': {}",
                name_list(links)
            ),
        }),
        ChainError::NoPath { tip, .. } if urdf.descendants(tip).iter().any(|l| l == base) => {
            Some("swap --base and --tip".to_string())
        }
        ChainError::NoPath { reachable, .. } if reachable.is_empty() => Some(format!(
            "no link hangs below the base '{base}': choose another --base"
        )),
        ChainError::NoPath { .. } => Some(format!(
            "choose --tip among the links reachable from '{base}' (listed above)"
        )),
        _ => None,
    };
    match hint {
        Some(h) => CliError::with_hint(e, h),
        None => CliError::input(e),
    }
}

/// Writes `contents` to `path` atomically, refusing to overwrite `input` unless
/// `in_place`, in which case the original is kept as `<path>.bak` (for commands that
/// offer `--in-place`; see [`write_derived`] for the others).
pub fn write_output(
    path: &Path,
    contents: &[u8],
    input: Option<&Path>,
    in_place: bool,
) -> CliResult {
    if let Some(input) = input {
        if same_file(path, input) {
            if !in_place {
                return Err(CliError::with_hint(
                    format!("refusing to overwrite the input file {}", input.display()),
                    "write to another file with --out, or pass --in-place (the original is kept as .bak)",
                ));
            }
            let mut bak = path.as_os_str().to_owned();
            bak.push(".bak");
            let bak = PathBuf::from(bak);
            std::fs::copy(path, &bak).map_err(|e| {
                CliError::input(format!(
                    "{}: cannot keep the original as {}: {e}",
                    path.display(),
                    bak.display()
                ))
            })?;
        }
    }
    write_atomic(path, contents)
}

/// Writes `contents` (computed from `input`) to `path` atomically, refusing to
/// overwrite `input`: for commands without `--in-place`.
pub fn write_derived(path: &Path, contents: &[u8], input: &Path) -> CliResult {
    if same_file(path, input) {
        return Err(CliError::with_hint(
            format!("refusing to overwrite the input file {}", input.display()),
            "write the output to another file with --out",
        ));
    }
    write_atomic(path, contents)
}

/// Whether two paths name the same existing file (after resolving links and `..`).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

fn write_atomic(path: &Path, contents: &[u8]) -> CliResult {
    urdfcal::urdf::write::write_atomic(path, contents)
        .map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))
}

/// Reports ignored CSV columns once on stderr.
pub fn note_ignored(file: &str, columns: &[String]) {
    if !columns.is_empty() {
        eprintln!("note: {file}: ignoring column(s) {}", columns.join(", "));
    }
}
