//! Errors in the truck description: which file, which link or element, what is wrong.

use std::path::PathBuf;

/// Everything that can be wrong with a truck description, a preset, a scenario or an
/// override. Each variant names where the problem is.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file is not text (with the position of the first bad byte), or too large.
    #[error(transparent)]
    Source(#[from] crate::source::SourceError),
    /// A file that another names (the truck file's `urdf`, `presets`, `scenarios`)
    /// cannot be read.
    #[error("{}{}: {key} = \"{value}\": {error}", file.display(), line_suffix(*line))]
    Referenced {
        /// The file that names it.
        file: PathBuf,
        /// The line of the key.
        line: Option<usize>,
        /// The key.
        key: &'static str,
        /// The file name as written.
        value: String,
        /// What is wrong with the file.
        error: Box<ModelError>,
    },
    /// A problem at a line and column of a file.
    #[error("{}:{line}:{column}: {problem}", path.display())]
    At {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong, with the element or key.
        problem: String,
    },
    /// A file is not valid TOML or URDF, or does not have the expected fields.
    #[error("{}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (with the line where the parser gives one).
        message: String,
    },
    /// A link the truck needs is not in the URDF.
    #[error("{}: link '{link}' is missing; {needed_by}", path.display())]
    MissingLink {
        /// The URDF file.
        path: PathBuf,
        /// The missing link.
        link: String,
        /// Who needs it.
        needed_by: String,
    },
    /// A link has a bad mass, inertia or pose.
    #[error("{}{}: link '{link}': {problem}", path.display(), line_suffix(*line))]
    BadLink {
        /// The URDF file.
        path: PathBuf,
        /// The line where the link is declared, when found.
        line: Option<usize>,
        /// The link.
        link: String,
        /// What is wrong.
        problem: String,
    },
    /// A joint of the URDF is inconsistent.
    #[error("{}{}: joint '{joint}': {problem}", path.display(), line_suffix(*line))]
    BadJoint {
        /// The URDF file.
        path: PathBuf,
        /// The line where the joint is declared, when found.
        line: Option<usize>,
        /// The joint.
        joint: String,
        /// What is wrong.
        problem: String,
    },
    /// A force element or constraint is inconsistent.
    #[error("{}{}: element '{element}': {problem}", path.display(), line_suffix(*line))]
    BadElement {
        /// The force-element file.
        path: PathBuf,
        /// The line where the element is declared, when found.
        line: Option<usize>,
        /// The element (or constraint) name.
        element: String,
        /// What is wrong.
        problem: String,
    },
    /// No preset of that name.
    #[error("unknown preset '{name}'; the presets{} are: {known}", in_file(file))]
    UnknownPreset {
        /// The presets file, if there is one.
        file: Option<PathBuf>,
        /// The name asked for.
        name: String,
        /// The presets that exist.
        known: String,
    },
    /// No design scenario of that number.
    #[error(
        "unknown design scenario {number}; Table 4.3{} has scenarios {known}",
        in_file(file)
    )]
    UnknownScenario {
        /// The scenarios file, if there is one.
        file: Option<PathBuf>,
        /// The number asked for.
        number: i64,
        /// The scenarios that exist.
        known: String,
    },
    /// An override (`--set`, a scene's `[set]`, a preset) is malformed or names
    /// something that does not exist.
    #[error("{origin}: '{text}': {problem}")]
    BadOverride {
        /// Where the override came from (`--set`, a file).
        origin: String,
        /// The override as written.
        text: String,
        /// What is wrong, with what is allowed.
        problem: String,
    },
}

fn in_file(file: &Option<PathBuf>) -> String {
    file.as_ref()
        .map(|f| format!(" (in {})", f.display()))
        .unwrap_or_default()
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}
