//! What every command shares: loading the robot, choosing the chain, errors.

use std::path::{Path, PathBuf};
use urdfcal::model::hint::Naming;
use urdfcal::model::Chain;
use urdfcal::urdf::Urdf;

/// A failure with its exit code: 2 for bad input or usage, 3 for a fit that is not
/// usable (`calibrate`), 1 for an internal failure.
#[derive(Debug)]
pub enum CliError {
    Input {
        message: String,
        hint: Option<String>,
    },
    /// The command ran but refuses its result: `message`, then `lines` as they are.
    Refused {
        message: String,
        lines: Vec<String>,
    },
    Internal(anyhow::Error),
}

/// The exit code of a refused result ([`CliError::Refused`]).
pub const EXIT_REFUSED: i32 = 3;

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
            CliError::Refused { message, lines } => {
                eprintln!("error: {message}");
                for l in lines {
                    eprintln!("{l}");
                }
                EXIT_REFUSED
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

/// `bytes` to the file `path`, atomically ([`write_all`] of one new output).
pub fn write_one(path: &Path, bytes: &[u8]) -> CliResult {
    write_all(&[Output {
        path,
        bytes,
        in_place: false,
    }])
}

/// `bytes` to `out` (atomically, as [`write_all`]) or, without `--out`, to standard
/// output; a standard output that cannot be written (a full disk; a closed pipe is
/// handled by SIGPIPE) is an input error, not a bug of urdfcal.
pub fn write_or_stdout(out: Option<&Path>, bytes: &[u8]) -> CliResult {
    match out {
        Some(path) => write_one(path, bytes),
        None => {
            use std::io::Write;
            let mut o = std::io::stdout().lock();
            o.write_all(bytes)
                .and_then(|()| o.flush())
                .map_err(|e| CliError::input(format!("standard output: cannot write: {e}")))
        }
    }
}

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
    /// `-0.01,0,0.1`. Default: 0,0,0. With several targets per pose (a `target`
    /// column), one per target: `--tool A=0.02,0,0.1 --tool B=-0.03,0.04,0.08` (a
    /// target without one starts from the unnamed `--tool`, else 0,0,0).
    #[arg(long, value_name = "[NAME=]X,Y,Z", value_parser = crate::targets::parse_tool_spec, allow_hyphen_values = true, action = clap::ArgAction::Append)]
    pub tool: Vec<crate::targets::ToolSpec>,
}

impl ToolArgs {
    /// The unnamed tool point, else 0,0,0 (see [`ToolArgs::single`] for commands
    /// without targets).
    pub fn point(&self) -> nalgebra::Vector3<f64> {
        let t = self
            .tool
            .iter()
            .find(|t| t.name.is_none())
            .map_or([0.0; 3], |t| t.point);
        nalgebra::Vector3::new(t[0], t[1], t[2])
    }

    /// Whether `--tool` was given.
    pub fn is_given(&self) -> bool {
        !self.tool.is_empty()
    }
}

/// [`parse_vec3`] within the plausibility limit of [`crate::checks::MAX_COORD_M`].
pub fn parse_tool(s: &str) -> Result<[f64; 3], String> {
    let v = parse_vec3(s)?;
    match crate::checks::tool(&v) {
        Ok(()) => Ok(v),
        Err(CliError::Input { message, hint }) => Err(match hint {
            Some(h) => format!("{message} (hint: {h})"),
            None => message,
        }),
        Err(CliError::Refused { message, .. }) => Err(message),
        Err(CliError::Internal(e)) => Err(e.to_string()),
    }
}

pub fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    parse_numbers(s, "three numbers")
}

/// `N` finite numbers separated by commas; `what` says which in the error
/// (`"three numbers"`: "expected three numbers separated by commas, got '…'").
pub fn parse_numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!("expected {what} separated by commas, got '{s}'"));
    }
    let mut v = [0.0; N];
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
            Some(p) => {
                let urdf = Urdf::from_file(p)?;
                crate::checks::urdf(&urdf)?;
                Ok(urdf)
            }
        }
    }

    pub fn load(&self) -> CliResult<Robot> {
        let urdf = self.load_urdf()?;
        let (base, tip) = self.chain_ends(&urdf)?;
        let chain = Chain::new(&urdf, &base, &tip).map_err(|e| {
            match urdfcal::model::hint::chain_hint(&urdf, &base, &e, Naming::Flags) {
                Some(h) => CliError::with_hint(e, h),
                None => CliError::input(e),
            }
        })?;
        Ok(Robot { urdf, chain })
    }

    /// The base and tip links: given, or the defaults ([`urdfcal::model::hint::chain_ends`]),
    /// with a note for each floating or planar root joint the default base skipped.
    pub fn chain_ends(&self, urdf: &Urdf) -> CliResult<(String, String)> {
        let note = |skipped: &[urdfcal::model::hint::SkippedJoint]| {
            for j in skipped {
                eprintln!(
                    "note: {}: the root joint '{}' is {}: the chain starts at its child '{}' \
                     (choose another with --base)",
                    urdf.file_name,
                    j.joint,
                    j.kind.as_str(),
                    j.child
                );
            }
        };
        let ends = urdfcal::model::hint::chain_ends(
            urdf,
            self.is_embedded(),
            self.base.as_deref(),
            self.tip.as_deref(),
        )
        .map_err(|e| {
            note(e.skipped());
            let hint = e.hint(Naming::Flags);
            CliError::with_hint(e, hint)
        })?;
        note(&ends.skipped);
        Ok((ends.base, ends.tip))
    }
}

/// The files a command reads and writes, by flag, checked once at the start of the
/// command, before any work ([`Files::check`]): no output may name an input or another
/// output. Two paths name the same file after resolving symbolic links and `..`, and
/// through a hard link too (same device and inode on unix).
#[derive(Default)]
pub struct Files {
    inputs: Vec<(&'static str, PathBuf)>,
    outputs: Vec<(&'static str, PathBuf)>,
    in_place: Option<InPlace>,
}

/// An output that may name its input: the commands with `--in-place`.
struct InPlace {
    output: &'static str,
    input: &'static str,
    allowed: bool,
}

/// What [`Files::check`] found: which output, if any, edits its input in place.
pub struct Checked {
    in_place: Option<&'static str>,
}

impl Checked {
    /// Whether the output of flag `output` is its input, edited with `--in-place`.
    pub fn is_in_place(&self, output: &str) -> bool {
        self.in_place == Some(output)
    }
}

impl Files {
    pub fn new() -> Files {
        Files::default()
    }

    /// A file read through `flag` (nothing when the flag was not given).
    pub fn input(mut self, flag: &'static str, path: Option<&Path>) -> Files {
        if let Some(p) = path {
            self.inputs.push((flag, p.to_path_buf()));
        }
        self
    }

    /// A file written through `flag` (nothing when the flag was not given).
    pub fn output(mut self, flag: &'static str, path: Option<&Path>) -> Files {
        if let Some(p) = path {
            self.outputs.push((flag, p.to_path_buf()));
        }
        self
    }

    /// `output` may name the same file as `input` when `allowed` (`--in-place` given).
    pub fn in_place(mut self, output: &'static str, input: &'static str, allowed: bool) -> Files {
        self.in_place = Some(InPlace {
            output,
            input,
            allowed,
        });
        self
    }

    /// Refuses (exit 2, naming both flags) an output that names an input or an earlier
    /// output, except the in-place output over its input when `--in-place` was given.
    pub fn check(&self) -> CliResult<Checked> {
        let mut in_place = None;
        for (k, (out_flag, out)) in self.outputs.iter().enumerate() {
            for (in_flag, input) in &self.inputs {
                if !same_file(out, input) {
                    continue;
                }
                let message = format!(
                    "{out_flag} and {in_flag} name the same file {}",
                    input.display()
                );
                match &self.in_place {
                    Some(ip) if ip.output == *out_flag && ip.input == *in_flag => {
                        if ip.allowed {
                            in_place = Some(*out_flag);
                            continue;
                        }
                        return Err(CliError::with_hint(
                            message,
                            format!(
                                "refusing to overwrite the input: give {out_flag} another file, \
                                 or pass --in-place to edit it (keeping the original as {0}.bak, \
                                 or {0}.bak.1, ... when taken)",
                                file_name(input)
                            ),
                        ));
                    }
                    _ => {
                        return Err(CliError::with_hint(
                            message,
                            format!(
                                "refusing to overwrite the input given with {in_flag}: \
                                 give {out_flag} another file"
                            ),
                        ))
                    }
                }
            }
            for (other_flag, other) in &self.outputs[..k] {
                if same_file(out, other) {
                    return Err(CliError::with_hint(
                        format!(
                            "{out_flag} and {other_flag} name the same file {}",
                            out.display()
                        ),
                        format!("give {out_flag} and {other_flag} different files"),
                    ));
                }
            }
        }
        Ok(Checked { in_place })
    }
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}

/// Whether two paths name the same file: the same device and inode on unix when both
/// exist (symbolic links, `..` and hard links), else the same path once symbolic links
/// and `..` are resolved as far as the path exists.
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
    }
    match (resolve(a), resolve(b)) {
        (Some(a), Some(b)) => a == b,
        _ => false,
    }
}

/// `p` made absolute: its longest existing ancestor canonicalised (links resolved),
/// the rest with `.` and `..` applied lexically.
fn resolve(p: &Path) -> Option<PathBuf> {
    let abs = std::env::current_dir().ok()?.join(p);
    for ancestor in abs.ancestors() {
        let Ok(mut base) = std::fs::canonicalize(ancestor) else {
            continue;
        };
        let rest = abs.strip_prefix(ancestor).ok()?;
        for c in rest.components() {
            match c {
                std::path::Component::ParentDir => {
                    base.pop();
                }
                std::path::Component::Normal(n) => base.push(n),
                _ => {}
            }
        }
        return Some(base);
    }
    None
}

/// A file to write with [`write_all`].
pub struct Output<'a> {
    pub path: &'a Path,
    pub bytes: &'a [u8],
    /// The file is the command's input, edited with `--in-place` ([`Checked::is_in_place`]):
    /// a symbolic link is followed (its target is edited) and the original is kept as
    /// `F.bak`, or `F.bak.1`, `F.bak.2`, ... when those exist.
    pub in_place: bool,
}

/// Writes new text files (none in place) by [`write_all`]: every one or none.
pub fn write_texts<P: AsRef<Path>>(texts: &[(P, String)]) -> CliResult {
    let outputs: Vec<Output> = texts
        .iter()
        .map(|(p, t)| Output {
            path: p.as_ref(),
            bytes: t.as_bytes(),
            in_place: false,
        })
        .collect();
    write_all(&outputs)
}

/// Writes every output or none: each to a temporary file in its target's folder
/// (flushed to disk), then the in-place backups, then the renames in order. On any
/// error the temporary files (and the backups, if nothing was renamed) are removed.
pub fn write_all(outputs: &[Output]) -> CliResult {
    let mut staging = Staging::default();
    for o in outputs {
        staging.stage(o)?;
    }
    staging.back_up()?;
    staging.commit()?;
    for b in &staging.backups {
        eprintln!("note: the original is kept as {}", b.display());
    }
    Ok(())
}

/// The files of a [`write_all`] under way; dropping it removes what is left over.
#[derive(Default)]
struct Staging {
    files: Vec<Staged>,
    backups: Vec<PathBuf>,
    renamed: usize,
}

struct Staged {
    /// As the user wrote it, for messages.
    path: PathBuf,
    /// Where the file goes (an in-place output's link resolved).
    dest: PathBuf,
    /// The temporary file, until it is renamed.
    tmp: Option<PathBuf>,
    in_place: bool,
}

fn cannot_write(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::input(format!("{}: cannot write: {e}", path.display()))
}

impl Staging {
    fn stage(&mut self, o: &Output) -> CliResult {
        let dest = if o.in_place {
            std::fs::canonicalize(o.path).map_err(|e| cannot_write(o.path, e))?
        } else {
            o.path.to_path_buf()
        };
        if dest.is_dir() {
            return Err(cannot_write(o.path, "is a folder; give a file name"));
        }
        let name = dest
            .file_name()
            .ok_or_else(|| cannot_write(o.path, "not a file path"))?
            .to_string_lossy()
            .into_owned();
        let dir = match dest.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        remove_stale(&dir, &name);
        let (tmp, mut file) =
            create_new(|n| dir.join(format!(".{name}.{}.{n}.tmp", std::process::id())))
                .map_err(|e| cannot_write(o.path, e))?;
        self.files.push(Staged {
            path: o.path.to_path_buf(),
            dest: dest.clone(),
            tmp: Some(tmp),
            in_place: o.in_place,
        });
        use std::io::Write;
        (|| {
            file.write_all(o.bytes)?;
            if let Ok(meta) = std::fs::metadata(&dest) {
                file.set_permissions(meta.permissions())?;
            }
            file.sync_all()
        })()
        .map_err(|e| cannot_write(o.path, e))
    }

    /// Copies each in-place target to the first free `F.bak`, `F.bak.1`, ...
    fn back_up(&mut self) -> CliResult {
        for f in self.files.iter().filter(|f| f.in_place) {
            let mut bak = f.dest.as_os_str().to_owned();
            bak.push(".bak");
            let bak = PathBuf::from(bak);
            let fail = |e: &dyn std::fmt::Display| {
                CliError::input(format!(
                    "{}: cannot keep the original as {}: {e}",
                    f.path.display(),
                    bak.display()
                ))
            };
            let (bak_path, mut file) = create_new(|n| {
                if n == 0 {
                    bak.clone()
                } else {
                    PathBuf::from(format!("{}.{n}", bak.display()))
                }
            })
            .map_err(|e| fail(&e))?;
            self.backups.push(bak_path);
            (|| {
                let mut src = std::fs::File::open(&f.dest)?;
                std::io::copy(&mut src, &mut file)?;
                file.set_permissions(src.metadata()?.permissions())?;
                file.sync_all()
            })()
            .map_err(|e| fail(&e))?;
        }
        Ok(())
    }

    fn commit(&mut self) -> CliResult {
        for f in &mut self.files {
            let tmp = f.tmp.as_ref().expect("staged");
            std::fs::rename(tmp, &f.dest).map_err(|e| cannot_write(&f.path, e))?;
            f.tmp = None;
            self.renamed += 1;
            // Make the rename durable (best effort: not every platform opens a folder).
            if let Some(d) = f.dest.parent().filter(|d| !d.as_os_str().is_empty()) {
                if let Ok(d) = std::fs::File::open(d) {
                    let _ = d.sync_all();
                }
            }
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        for f in &self.files {
            if let Some(t) = &f.tmp {
                let _ = std::fs::remove_file(t);
            }
        }
        if self.renamed == 0 {
            for b in &self.backups {
                let _ = std::fs::remove_file(b);
            }
        }
    }
}

/// Removes the temporary files a killed run left for target `name` in `dir`: named
/// `.{name}.{pid}.{n}.tmp` (as [`Staging::stage`] names them) by a process that no longer
/// runs (unix: `kill(pid, 0)` fails with ESRCH), with a note naming each. Elsewhere, or
/// when the process may still run, the file is only named in a note.
fn remove_stale(dir: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let prefix = format!(".{name}.");
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = file
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(".tmp"))
        else {
            continue;
        };
        let Some((pid, n)) = rest.split_once('.') else {
            continue;
        };
        let (Ok(pid), Ok(_)) = (pid.parse::<u32>(), n.parse::<u32>()) else {
            continue;
        };
        if pid == std::process::id() {
            continue;
        }
        let path = e.path();
        if process_is_gone(pid) && std::fs::remove_file(&path).is_ok() {
            eprintln!(
                "note: removed {}, a temporary file left by an interrupted run",
                path.display()
            );
        } else {
            eprintln!(
                "note: {} looks like a temporary file of another run (process {pid}); \
                 remove it if no urdfcal is running",
                path.display()
            );
        }
    }
}

/// Whether process `pid` surely no longer exists.
fn process_is_gone(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return false;
        };
        // SAFETY: signal 0 only checks whether the process exists; nothing is sent.
        let r = unsafe { libc::kill(pid, 0) };
        r != 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        false
    }
}

/// Creates the first of `name(0)`, `name(1)`, ... that does not exist yet (never
/// opening an existing file).
fn create_new(name: impl Fn(u32) -> PathBuf) -> std::io::Result<(PathBuf, std::fs::File)> {
    for n in 0..10_000u32 {
        let p = name(n);
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&p)
        {
            Ok(f) => return Ok((p, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("no free file name"))
}

/// Reports ignored CSV columns once on stderr.
pub fn note_ignored(file: &str, columns: &[String]) {
    if !columns.is_empty() {
        eprintln!("note: {file}: ignoring column(s) {}", short_list(columns));
    }
}

pub use urdfcal::show::short_list;
