//! The FMU archive: `modelDescription.xml`, the shared library under `binaries/` and the
//! truck's description under `resources/` (its files by their paths relative to the
//! folder that holds them all, and `truckride.toml`). One library serves every truck.

use std::io::Write;
use std::path::{Component, Path, PathBuf};

use super::CoSimError;
use super::build::layout;
use super::config::{CONFIG_FILE, CoSimConfig};
use super::model_description::{self, FmiVersion, MODEL_IDENTIFIER};
use crate::vehicle::Description;

/// The largest shared library an export reads, bytes.
const MAX_LIBRARY_BYTES: u64 = 1 << 30;

/// What an export wrote: the archive's bytes and what it holds.
#[derive(Debug, Clone)]
pub struct Exported {
    /// The archive.
    pub bytes: Vec<u8>,
    /// The files under `resources/`, relative to it.
    pub resources: Vec<PathBuf>,
    /// How many inputs, outputs and parameters it declares.
    pub inputs: usize,
    /// Outputs.
    pub outputs: usize,
    /// Parameters.
    pub parameters: usize,
    /// The description's token.
    pub token: String,
    /// What the description warned of.
    pub warnings: Vec<String>,
}

/// Builds the FMU of `config` (its `truck` the truck file's path as given) with the
/// shared library at `library`.
pub fn export_fmu(
    version: FmiVersion,
    mut config: CoSimConfig,
    library: &Path,
) -> Result<Exported, CoSimError> {
    let truck_file = config.truck.clone();
    let description = Description::load(&truck_file)?;
    // Each file by its resolved path, once (four elements may share one FMU).
    let mut files: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (p, _) in description.files() {
        let abs = absolute(p)?;
        if !files.iter().any(|(_, a)| *a == abs) {
            files.push((p.clone(), abs));
        }
    }
    let root = common_folder(files.iter().map(|(_, a)| a.as_path()))?;
    let relative = |abs: &Path| -> PathBuf {
        abs.strip_prefix(&root)
            .expect("under the common folder")
            .to_path_buf()
    };
    config.truck = relative(&absolute(&truck_file)?);
    // Refused here, not in the master, when it cannot run at its step on its rig.
    let (variables, truck) = layout(&config, &description)?;
    let can_get_and_set_state = truck.elements.iter().all(|e| {
        e.law
            .controller()
            .is_none_or(|c| c.binding.fmu.description.can_get_and_set_state)
    });
    let about = format!(
        "truckride's 3D truck ({}, preset {}) on a {}-post {} rig",
        truck_file.display(),
        config.preset,
        truck.plates.len(),
        config.rig.as_str()
    );
    let xml = model_description::xml(version, &config, &variables, &about, can_get_and_set_state);
    let so = crate::source::read_bytes(library, MAX_LIBRARY_BYTES)
        .map_err(|e| CoSimError::Export(format!("the FMU library {}: {e}", library.display())))?;
    check_library(&so, version)
        .map_err(|e| CoSimError::Export(format!("the FMU library {}: {e}", library.display())))?;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut add = |name: &str, bytes: &[u8]| -> Result<(), CoSimError> {
        zip.start_file(name, options)
            .and_then(|()| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| CoSimError::Export(format!("the archive's {name}: {e}")))
    };
    add("modelDescription.xml", xml.as_bytes())?;
    add(
        &format!(
            "binaries/{}/{MODEL_IDENTIFIER}.so",
            version.platform_folder()
        ),
        &so,
    )?;
    let mut resources = Vec::new();
    for (f, abs) in &files {
        let rel = relative(abs);
        let bytes = crate::source::read_bytes(f, crate::source::MAX_TEXT_BYTES)
            .map_err(|e| CoSimError::Export(format!("{}: {e}", f.display())))?;
        add(&format!("resources/{}", slash(&rel)), &bytes)?;
        resources.push(rel);
    }
    add(
        &format!("resources/{CONFIG_FILE}"),
        config.to_toml().as_bytes(),
    )?;
    resources.push(PathBuf::from(CONFIG_FILE));
    let bytes = zip
        .finish()
        .map_err(|e| CoSimError::Export(format!("the archive: {e}")))?
        .into_inner();
    let count = |c| variables.all().iter().filter(|v| v.causality == c).count();
    Ok(Exported {
        bytes,
        resources,
        inputs: count(super::Causality::Input),
        outputs: count(super::Causality::Output),
        parameters: count(super::Causality::Parameter),
        token: model_description::token(&config, &variables),
        warnings: description.warnings().to_vec(),
    })
}

/// Whether `bytes` are an FMU library for `version`: a shared object for Linux x86-64
/// that exports the functions a master calls first (FMI 2.0 `fmi2Instantiate`, FMI 3.0
/// `fmi3InstantiateCoSimulation`); why not.
pub fn check_library(bytes: &[u8], version: FmiVersion) -> Result<(), String> {
    use object::{Object, ObjectSymbol};
    let file = object::File::parse(bytes)
        .map_err(|e| format!("it is not a shared library (an ELF file): {e}"))?;
    if file.architecture() != object::Architecture::X86_64 {
        return Err(format!(
            "it is for {:?}, not Linux x86-64",
            file.architecture()
        ));
    }
    if file.kind() != object::ObjectKind::Dynamic {
        return Err(format!(
            "it is an ELF {:?} file, not a shared library",
            file.kind()
        ));
    }
    let first = match version {
        FmiVersion::Two => "fmi2Instantiate",
        FmiVersion::Three => "fmi3InstantiateCoSimulation",
    };
    let exported = file
        .dynamic_symbols()
        .any(|s| s.is_definition() && s.name() == Ok(first));
    if !exported {
        return Err(format!(
            "it does not export {first}: it is not an FMI {} library (truckride's is lib{MODEL_IDENTIFIER}.so, beside the program)",
            version.as_str()
        ));
    }
    Ok(())
}

fn absolute(p: &Path) -> Result<PathBuf, CoSimError> {
    std::fs::canonicalize(p).map_err(|e| CoSimError::Export(format!("{}: {e}", p.display())))
}

/// The deepest folder that holds every file (resolved paths).
fn common_folder<'a>(files: impl Iterator<Item = &'a Path>) -> Result<PathBuf, CoSimError> {
    let mut root: Option<PathBuf> = None;
    for f in files {
        let dir = f.parent().map(Path::to_path_buf).unwrap_or_default();
        root = Some(match root {
            None => dir,
            Some(r) => {
                let common: PathBuf = r
                    .components()
                    .zip(dir.components())
                    .take_while(|(a, b)| a == b)
                    .map(|(a, _)| a)
                    .collect();
                common
            }
        });
    }
    root.ok_or_else(|| CoSimError::Export("the truck description read no file".into()))
}

/// A relative path with `/` between its parts, as a zip archive names it.
fn slash(p: &Path) -> String {
    p.components()
        .filter_map(|c| match c {
            Component::Normal(s) => Some(s.to_string_lossy().into_owned()),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("/")
}
