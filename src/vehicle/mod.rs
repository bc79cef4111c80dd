//! The truck described once: bodies from the URDF, force elements and guides from the
//! truck's TOML file, named presets and the thesis' design scenarios, and overrides.
//!
//! [`Description::load`] reads the files; [`Description::truck`] applies a [`Variant`]
//! (preset, scenario, overrides) and returns a validated, immutable [`Truck`] that every
//! model reads. All checks of bad input live here, so the models can trust what they get.

mod body;
mod catalogue;
mod element;
mod error;
mod overrides;
mod plate;
mod plausible;
mod stations;
mod urdf;
mod urdf_schema;
mod validate;
mod wheel;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

pub use body::{Body, BodyRole, Joint, JointKind, Shape, Visual};
pub(crate) use catalogue::overrides_from_table;
pub use catalogue::{Preset, Scenario};
pub use element::{Constraint, Dof, ElementRole, ForceElement, Lump};
pub use error::ModelError;
pub use overrides::{LINK_FIELDS, Override, Settable, settable};
pub use plate::{MAX_AXLES, MAX_PLATES, PerPlate, Plate, Plates, Side};
pub use stations::MIN_AXLE_SPACING_M;
pub use wheel::TyreGeometry;

/// The default preset: Table 4.2, the existing Type-1 truck.
pub const DEFAULT_PRESET: &str = "table-4.2";

/// The URDF link names the truck is made of. Both models find their bodies by these.
pub mod links {
    use super::{BodyRole, Plates};

    /// The rig's ground, root of the URDF tree.
    pub const WORLD: &str = "world";
    /// The chassis.
    pub const CHASSIS: &str = "chassis";
    /// The cabin.
    pub const CABIN: &str = "cabin";
    /// The front axle of a truck whose axles have the default names.
    pub const FRONT_AXLE: &str = "front_axle";
    /// The rear axle of a two-axle truck whose axles have the default names.
    pub const REAR_AXLE: &str = "rear_axle";
    /// The driver's seat.
    pub const DRIVER_SEAT: &str = "driver_seat";
    /// The co-driver's seat.
    pub const CODRIVER_SEAT: &str = "codriver_seat";

    /// The links every truck has, whatever its axles.
    pub const BODIES: [&str; 5] = [WORLD, CHASSIS, CABIN, DRIVER_SEAT, CODRIVER_SEAT];

    /// An axle's link: `AXLE_axle` (`front_axle`, `drive_1_axle`).
    pub fn axle(name: &str) -> String {
        format!("{name}_axle")
    }

    /// Every link a truck of these plates (and so axles) needs: the bodies, each axle's
    /// link and its two plates'.
    pub fn all(plates: &Plates) -> Vec<String> {
        let mut out: Vec<String> = BODIES.iter().map(|s| s.to_string()).collect();
        out.extend(plates.axles().iter().map(|a| axle(a)));
        out.extend(plates.iter().map(|p| plates.link(p)));
        out
    }

    /// The role of a link of a truck of these plates, from its name.
    pub fn role_of(name: &str, plates: &Plates) -> Option<BodyRole> {
        Some(match name {
            WORLD => BodyRole::Ground,
            CHASSIS => BodyRole::Chassis,
            CABIN => BodyRole::Cabin,
            DRIVER_SEAT => BodyRole::DriverSeat,
            CODRIVER_SEAT => BodyRole::CodriverSeat,
            other => {
                if let Some(i) = plates.axles().iter().position(|a| axle(a) == other) {
                    return Some(BodyRole::Axle(i));
                }
                return plates.by_link(other).map(BodyRole::Plate);
            }
        })
    }
}

/// Which parameter set to build: a preset, optionally a design scenario of Table 4.3,
/// then overrides, applied in that order.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Preset name (`table-4.2`, `matlab-listing`).
    pub preset: String,
    /// Design scenario number (1..=12), applied to the cabin mounts.
    pub scenario: Option<u32>,
    /// Overrides, applied last, in order.
    pub overrides: Vec<Override>,
}

impl Default for Variant {
    fn default() -> Self {
        Variant {
            preset: DEFAULT_PRESET.to_string(),
            scenario: None,
            overrides: Vec::new(),
        }
    }
}

/// How a body is held on its parent: free only along and about these axes (vehicle
/// frame, at the design pose).
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// The link it is guided on.
    pub parent: String,
    /// Free translation axes (unit).
    pub free_translations: Vec<Vector3<f64>>,
    /// Free rotation axes (unit), through the guided link's origin.
    pub free_rotations: Vec<Vector3<f64>>,
}

/// The validated, immutable description of one truck on the rig.
#[derive(Debug, Clone)]
pub struct Truck {
    /// The URDF robot name.
    pub name: String,
    /// The truck file this came from.
    pub truck_file: PathBuf,
    /// The URDF file this came from.
    pub urdf_file: PathBuf,
    /// Gravitational acceleration, m/s^2.
    pub gravity_m_s2: f64,
    /// Its axles' names, front first, and so the rig's plates (two per axle).
    pub plates: Plates,
    /// Bodies (and plates, and the ground).
    pub bodies: Vec<Body>,
    /// URDF joints.
    pub joints: Vec<Joint>,
    /// Force elements.
    pub elements: Vec<ForceElement>,
    /// Guides the URDF cannot express.
    pub constraints: Vec<Constraint>,
    /// Bodies the half truck carries rigidly with another (`[[lump]]`).
    pub lumps: Vec<Lump>,
    /// The preset, scenario and overrides that made this truck.
    pub variant: Variant,
    /// What is legal but implausible in this truck: its description's and its variant's
    /// (an override that leaves a law with no force).
    pub warnings: Vec<String>,
}

impl Truck {
    /// The body of a link, if the truck has it.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// The body with a role. Validation guarantees that every role exists.
    pub fn body_with_role(&self, role: BodyRole) -> &Body {
        self.bodies
            .iter()
            .find(|b| b.role == role)
            .expect("a validated truck has every body")
    }

    /// The elements of a group (e.g. both `cabin_mount_front` instances).
    pub fn group<'a>(&'a self, group: &'a str) -> impl Iterator<Item = &'a ForceElement> + 'a {
        self.elements.iter().filter(move |e| e.group == group)
    }

    /// Group names in file order, each once.
    pub fn groups(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for e in &self.elements {
            if !out.contains(&e.group.as_str()) {
                out.push(&e.group);
            }
        }
        out
    }

    /// Wheelbase: the front axle's CG ahead of the last axle's, m (of a two-axle truck,
    /// the distance after which its rear plates see a road event its front plates saw).
    pub fn wheelbase_m(&self) -> f64 {
        self.axle_behind_front_m(self.plates.axles().len() - 1)
    }

    /// How far axle `axle` (from the front) rides behind the front axle, m: a road event
    /// reaches its plates that much later.
    pub fn axle_behind_front_m(&self, axle: usize) -> f64 {
        self.body_with_role(BodyRole::Axle(0)).cg_m.x
            - self.body_with_role(BodyRole::Axle(axle)).cg_m.x
    }

    /// Each axle's distance behind the front axle, m, front first.
    pub fn axles_behind_front_m(&self) -> Vec<f64> {
        (0..self.plates.axles().len())
            .map(|i| self.axle_behind_front_m(i))
            .collect()
    }

    /// A plate's name (`front_left`, `drive_1_right`).
    pub fn plate_name(&self, p: Plate) -> String {
        self.plates.name(p)
    }

    /// How a link is held on another, if it is: a guide of the truck file, or a URDF
    /// prismatic, revolute or fixed joint. `None` for a free (floating) body.
    pub fn guide(&self, link: &str) -> Option<Guide> {
        if let Some(c) = self.constraints.iter().find(|c| c.link == link) {
            let r = self
                .body(&c.relative_to)
                .map(|b| b.vehicle_from_link.rotation)
                .unwrap_or_default();
            let mut g = Guide {
                parent: c.relative_to.clone(),
                free_translations: Vec::new(),
                free_rotations: Vec::new(),
            };
            for d in &c.free {
                match d {
                    Dof::X => g.free_translations.push(r * Vector3::x()),
                    Dof::Y => g.free_translations.push(r * Vector3::y()),
                    Dof::Z => g.free_translations.push(r * Vector3::z()),
                    Dof::Roll => g.free_rotations.push(r * Vector3::x()),
                    Dof::Pitch => g.free_rotations.push(r * Vector3::y()),
                    Dof::Yaw => g.free_rotations.push(r * Vector3::z()),
                }
            }
            return Some(g);
        }
        let j = self.joints.iter().find(|j| j.child == link)?;
        let parent = j.parent.clone();
        match j.kind {
            JointKind::Floating | JointKind::Planar => None,
            JointKind::Prismatic => Some(Guide {
                parent,
                free_translations: vec![j.axis],
                free_rotations: vec![],
            }),
            JointKind::Revolute => Some(Guide {
                parent,
                free_translations: vec![],
                free_rotations: vec![j.axis],
            }),
            JointKind::Fixed => Some(Guide {
                parent,
                free_translations: vec![],
                free_rotations: vec![],
            }),
        }
    }

    /// Whether a law of the truck is nonlinear in its own right (friction, a gas law, a
    /// damper's asymmetric or digressive curve): the 3D truck's `nonlinear_laws` effect.
    pub fn has_nonlinear_laws(&self) -> bool {
        self.elements.iter().any(|e| !e.law.is_linear())
    }

    /// Total mass of the dynamic bodies, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| b.role.is_dynamic())
            .map(|b| b.mass_kg)
            .sum()
    }
}

/// The truck description as read from the files, with its presets and scenarios.
#[derive(Debug, Clone)]
pub struct Description {
    base: Truck,
    presets_file: Option<PathBuf>,
    scenarios_file: Option<PathBuf>,
    rig_file: Option<PathBuf>,
    presets: Vec<Preset>,
    scenarios: Vec<Scenario>,
    /// Every file read, with what it is (`the truck file`, `the URDF`, ...).
    files: Vec<(PathBuf, &'static str)>,
    /// Legal but implausible input found while reading.
    warnings: Vec<String>,
}

/// The files a truck is read from: the truck file, its URDF and meshes, the files its
/// elements' laws read (an FMU), with what each is.
fn files_read(base: &Truck, meshes: &[PathBuf]) -> Vec<(PathBuf, &'static str)> {
    let mut files = vec![
        (base.truck_file.clone(), "the truck file"),
        (base.urdf_file.clone(), "the URDF"),
    ];
    files.extend(meshes.iter().map(|m| (m.clone(), "a mesh of the URDF")));
    for e in &base.elements {
        files.extend(
            e.law
                .files()
                .into_iter()
                .map(|f| (f, "a file of an element's law")),
        );
    }
    files
}

impl Description {
    /// The default truck file: `$TRUCKRIDE_MODELS/truck.toml`, else `models/truck.toml`
    /// under the current directory, else the one shipped with the source tree.
    pub fn default_path() -> PathBuf {
        if let Some(dir) = std::env::var_os("TRUCKRIDE_MODELS") {
            return PathBuf::from(dir).join("truck.toml");
        }
        let here = PathBuf::from("models/truck.toml");
        if here.is_file() {
            return here;
        }
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/truck.toml")
    }

    /// Reads and validates a truck file, its URDF, presets and scenarios.
    pub fn load(truck_file: &Path) -> Result<Self, ModelError> {
        let text = read_text(truck_file)?;
        Self::parse(&text, truck_file)
    }

    /// As [`Description::load`], from the truck file's text (other files are read
    /// relative to `truck_file`'s folder).
    pub fn parse(text: &str, truck_file: &Path) -> Result<Self, ModelError> {
        let file: element::TruckFile = toml::from_str(text).map_err(|e| ModelError::Syntax {
            path: truck_file.to_path_buf(),
            message: e.to_string(),
        })?;
        let dir = truck_file.parent().unwrap_or(Path::new("."));
        let urdf_file = dir.join(&file.urdf);
        // A referenced file that cannot be read is named with the key that names it.
        let referenced = |key: &'static str, value: &str| {
            let truck_file = truck_file.to_path_buf();
            let line = urdf::line_of(text, &format!("{key} = "));
            let value = value.to_string();
            move |error: ModelError| match error {
                ModelError::Source(crate::source::SourceError::Io { .. }) => {
                    ModelError::Referenced {
                        file: truck_file,
                        line,
                        key,
                        value,
                        error: Box::new(error),
                    }
                }
                other => other,
            }
        };
        let plates = element::axles(&file.axles).map_err(|problem| ModelError::Syntax {
            path: truck_file.to_path_buf(),
            message: match urdf::line_of(text, "axles = ") {
                Some(line) => format!("line {line}: axles: {problem}"),
                None => format!("axles: {problem}"),
            },
        })?;
        let model = urdf::read(&urdf_file, &plates).map_err(referenced("urdf", &file.urdf))?;
        let base = Truck {
            name: model.robot_name.clone(),
            truck_file: truck_file.to_path_buf(),
            urdf_file,
            gravity_m_s2: file.gravity_m_s2,
            plates,
            bodies: model.bodies.clone(),
            joints: model.joints.clone(),
            elements: file
                .element
                .iter()
                .map(|table| {
                    element::read_element(table, dir).map_err(|(name, problem)| {
                        ModelError::BadElement {
                            path: truck_file.to_path_buf(),
                            line: urdf::line_of(text, &format!("name = \"{name}\"")),
                            element: name,
                            problem,
                        }
                    })
                })
                .map(|e| {
                    e.map(|mut e| {
                        e.line = urdf::line_of(text, &format!("name = \"{}\"", e.name));
                        e
                    })
                })
                .collect::<Result<_, _>>()?,
            constraints: file
                .constraint
                .into_iter()
                .map(|c| Constraint {
                    link: c.link,
                    relative_to: c.relative_to,
                    free: c.free,
                })
                .collect(),
            lumps: file
                .lump
                .into_iter()
                .map(|l| Lump {
                    link: l.link,
                    into: l.into,
                    why: l.why,
                })
                .collect(),
            variant: Variant::default(),
            warnings: Vec::new(),
        };
        validate::truck(&base)?;
        let mut files = files_read(&base, &model.meshes);
        let mut warnings = model.warnings.clone();
        warnings.extend(validate::warnings(&base));
        let presets = match &file.presets {
            Some(p) => {
                files.push((dir.join(p), "the presets file"));
                catalogue::read_presets(&dir.join(p)).map_err(referenced("presets", p))?
            }
            None => vec![Preset::identity()],
        };
        let scenarios = match &file.scenarios {
            Some(s) => {
                files.push((dir.join(s), "the scenarios file"));
                catalogue::read_scenarios(&dir.join(s)).map_err(referenced("scenarios", s))?
            }
            None => Vec::new(),
        };
        let rig_file = file.rig.as_ref().map(|r| dir.join(r));
        if let (Some(path), Some(name)) = (&rig_file, &file.rig) {
            // Read by the rig (`crate::rig::RigFile`); a missing one is the truck file's
            // error, named with its key.
            read_text(path).map_err(referenced("rig", name))?;
            files.push((path.clone(), "the rig file"));
        }
        Ok(Description {
            rig_file,
            presets_file: file.presets.as_ref().map(|p| dir.join(p)),
            scenarios_file: file.scenarios.as_ref().map(|p| dir.join(p)),
            base,
            presets,
            scenarios,
            files,
            warnings,
        })
    }

    /// The truck as the files describe it, before any preset.
    pub fn base(&self) -> &Truck {
        &self.base
    }

    /// The rig file the truck file names (`rig = ...`), if any: the rig's servo
    /// parameters and limits beyond the URDF's (read by [`crate::rig::RigFile::load`]).
    pub fn rig_file(&self) -> Option<&Path> {
        self.rig_file.as_deref()
    }

    /// Every file the description was read from, with what it is: no output may replace
    /// one of them.
    pub fn files(&self) -> &[(PathBuf, &'static str)] {
        &self.files
    }

    /// Legal but implausible input found in the description (URDF elements that are not
    /// used, a gravity that is not the Earth's, ...).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The named presets.
    pub fn presets(&self) -> &[Preset] {
        &self.presets
    }

    /// The design scenarios (Table 4.3).
    pub fn scenarios(&self) -> &[Scenario] {
        &self.scenarios
    }

    /// A design scenario by number.
    pub fn scenario(&self, number: u32) -> Result<&Scenario, ModelError> {
        self.scenarios
            .iter()
            .find(|s| s.number == number)
            .ok_or_else(|| ModelError::UnknownScenario {
                file: self.scenarios_file.clone(),
                number: number.into(),
                known: catalogue::scenario_range(&self.scenarios),
            })
    }

    /// Builds the truck of a variant: preset, then scenario, then overrides; validated.
    pub fn truck(&self, variant: &Variant) -> Result<Truck, ModelError> {
        let preset = self
            .presets
            .iter()
            .find(|p| p.name == variant.preset)
            .ok_or_else(|| ModelError::UnknownPreset {
                file: self.presets_file.clone(),
                name: variant.preset.clone(),
                known: self
                    .presets
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let mut truck = self.base.clone();
        for o in &preset.overrides {
            o.apply(&mut truck)?;
        }
        if let Some(n) = variant.scenario {
            for o in self.scenario(n)?.overrides() {
                o.apply(&mut truck)?;
            }
        }
        for o in &variant.overrides {
            o.apply(&mut truck)?;
        }
        validate::truck(&truck)?;
        truck.variant = variant.clone();
        truck.warnings = self.warnings.clone();
        for w in validate::warnings(&truck) {
            if !truck.warnings.contains(&w) {
                truck.warnings.push(w);
            }
        }
        Ok(truck)
    }
}

/// Reads a URDF's text as truckride does (strictly, then with urdf-rs), without the rest
/// of a truck description: the links as bodies. For tools and tests of the reader.
pub fn parse_urdf(text: &str, path: &Path) -> Result<Vec<Body>, ModelError> {
    Ok(urdf::parse(text, path, &Plates::default())?.bodies)
}

pub(crate) fn read_text(path: &Path) -> Result<String, ModelError> {
    Ok(crate::source::read_text(path)?)
}
