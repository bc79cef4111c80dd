//! Force elements (tyres, springs and dampers, mounts, anti-roll bars, locators) and
//! guides, as written in the truck's TOML file. Each element names its role (what it is
//! in the truck) and its force law (`crate::elements`), whose parameters it gives beside
//! its own keys.

use nalgebra::Point3;
use serde::Deserialize;

use crate::elements::Law;

pub use crate::kinds::ElementRole;

/// A force element between two links, at the design geometry: its two attachment points
/// and its force law (`crate::elements`), which acts in the element's axes (the parent's,
/// with z along the extension between the upper and the lower point).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceElement {
    /// Unique name, e.g. `cabin_mount_front_left`.
    pub name: String,
    /// Group name shared by the left and right instances, e.g. `cabin_mount_front`.
    pub group: String,
    /// What the element is.
    pub role: ElementRole,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Attachment on the parent, vehicle frame at the design pose, m.
    pub parent_point_m: Point3<f64>,
    /// Attachment on the child, vehicle frame at the design pose, m.
    pub child_point_m: Point3<f64>,
    /// Its force law with its parameters.
    pub law: Law,
    /// The line of the truck file where it is declared, when known.
    pub line: Option<usize>,
}

impl ForceElement {
    /// The vertical (extension) rate and damping of its law at the design geometry,
    /// without preload: the half truck's k and c for a linear law, N/m and N s/m.
    pub fn vertical_rates(&self) -> (f64, f64) {
        self.law.vertical_tangent(0.0)
    }

    /// Travel to the bump stop each way, m, if it has a stop.
    pub fn travel_m(&self) -> Option<f64> {
        self.law.travel_m()
    }

    /// The upper and the lower attachment point (by design height).
    pub fn upper_lower_points(&self) -> (Point3<f64>, Point3<f64>) {
        if self.child_point_m.z >= self.parent_point_m.z {
            (self.child_point_m, self.parent_point_m)
        } else {
            (self.parent_point_m, self.child_point_m)
        }
    }

    /// The link at the upper and at the lower attachment point.
    pub fn upper_lower_links(&self) -> (&str, &str) {
        if self.child_point_m.z >= self.parent_point_m.z {
            (&self.child, &self.parent)
        } else {
            (&self.parent, &self.child)
        }
    }
}

/// A degree of freedom of one body relative to another.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Translation along x (longitudinal).
    X,
    /// Translation along y (lateral).
    Y,
    /// Translation along z (vertical).
    Z,
    /// Rotation about x.
    Roll,
    /// Rotation about y.
    Pitch,
    /// Rotation about z.
    Yaw,
}

/// A guide the URDF cannot express: `link` moves relative to `relative_to` only in the
/// `free` degrees of freedom (axes of `relative_to`).
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// The guided link.
    pub link: String,
    /// The link it is guided on.
    pub relative_to: String,
    /// The degrees of freedom left free.
    pub free: Vec<Dof>,
}

/// A body that the 7-DOF half truck has no coordinate for, carried rigidly with one it
/// has (the engine with the chassis, a seat's frame with its pan): what the half truck
/// lumps, written down in the truck file with why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Lump {
    /// The lumped link.
    pub link: String,
    /// The half truck's body it moves with (chassis, cabin, an axle, a seat).
    pub into: String,
    /// What the lumping neglects, in the file's words.
    pub why: String,
}

/// The keys of an `[[element]]` that are the element's, not its law's.
const ELEMENT_KEYS: [&str; 8] = [
    "name",
    "group",
    "role",
    "law",
    "parent",
    "child",
    "parent_point",
    "child_point",
];

/// Reads one `[[element]]` of the truck file: its own keys, and the rest as its law's
/// parameters. The role decides which laws fit and which parameters must be given (a
/// deleted `k` line must not read as k = 0). An error comes with the element's name.
pub(crate) fn read_element(
    table: &toml::Table,
    dir: &std::path::Path,
) -> Result<ForceElement, (String, String)> {
    let name = match table.get("name") {
        Some(toml::Value::String(s)) => s.clone(),
        _ => return Err(("?".into(), "an element needs 'name' (a string)".into())),
    };
    let bad = |problem: String| (name.clone(), problem);
    let text = |key: &str| -> Result<Option<String>, (String, String)> {
        match table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(other) => Err(bad(format!("{key} = {other} must be a string"))),
        }
    };
    let required = |key: &str| -> Result<String, (String, String)> {
        text(key)?.ok_or_else(|| bad(format!("it needs '{key}'")))
    };
    let point = |key: &str| -> Result<Point3<f64>, (String, String)> {
        let v = table
            .get(key)
            .ok_or_else(|| bad(format!("it needs '{key}' ([x, y, z], m)")))?;
        let a = v
            .as_array()
            .filter(|a| a.len() == 3)
            .ok_or_else(|| bad(format!("{key} = {v} must be [x, y, z] in m")))?;
        let mut p = [0.0; 3];
        for (k, x) in a.iter().enumerate() {
            p[k] = match x {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                other => return Err(bad(format!("{key}: {other} is not a number"))),
            };
        }
        Ok(Point3::from(p))
    };
    let role_text = required("role")?;
    let role = ElementRole::parse(&role_text).ok_or_else(|| {
        bad(format!(
            "unknown role '{role_text}'; the roles are: {}",
            ElementRole::ALL.map(|r| r.as_str()).join(", ")
        ))
    })?;
    let law_name = required("law")?;
    let laws = crate::elements::laws_for(role);
    if !laws.contains(&law_name.as_str()) {
        return Err(bad(format!(
            "a {} cannot have the law '{law_name}'; its laws are: {}",
            role.as_str(),
            laws.join(", ")
        )));
    }
    let files = crate::elements::file_parameters(&law_name);
    if let Some(key) = files
        .iter()
        .find(|f| matches!(table.get(**f), Some(toml::Value::String(s)) if s.trim().is_empty()))
    {
        return Err(bad(format!(
            "{key} = \"\" names no file (give the file, relative to the truck file)"
        )));
    }
    let params: toml::Table = table
        .iter()
        .filter(|(k, _)| !ELEMENT_KEYS.contains(&k.as_str()))
        .map(|(k, v)| match v {
            // A file a law reads is given relative to the truck file.
            toml::Value::String(f) if files.contains(&k.as_str()) => (
                k.clone(),
                toml::Value::String(dir.join(f).display().to_string()),
            ),
            _ => (k.clone(), v.clone()),
        })
        .collect();
    // A key neither the element's nor its law's (a misspelt `k`) is said before what it
    // leaves missing.
    unknown_keys(&params, &law_name).map_err(bad)?;
    for key in crate::elements::required_for(&law_name, role) {
        if !params.contains_key(*key) {
            return Err(bad(format!("a {} needs '{key}'", role.as_str())));
        }
    }
    if role == ElementRole::Locator {
        if !(params.contains_key("k_lateral") || params.contains_key("k_longitudinal")) {
            return Err(bad(
                "a locator needs 'k_lateral' or 'k_longitudinal' (N/m)".into()
            ));
        }
        if let Some(k) = ["k", "c", "travel_m", "stop_k"]
            .iter()
            .find(|k| params.contains_key(**k))
        {
            return Err(bad(format!(
                "a locator has horizontal rates only; '{k}' has no place in it (make it another role)"
            )));
        }
    }
    let law = Law::parse(&law_name, &params).map_err(|e| bad(e.to_string()))?;
    Ok(ForceElement {
        group: text("group")?.unwrap_or_else(|| name.clone()),
        role,
        parent: required("parent")?,
        child: required("child")?,
        parent_point_m: point("parent_point")?,
        child_point_m: point("child_point")?,
        law,
        line: None,
        name,
    })
}

/// Refuses a key of an element's law table that its law does not take, with the nearest
/// key the element or its law takes.
fn unknown_keys(params: &toml::Table, law_name: &str) -> Result<(), String> {
    let law_keys = crate::elements::parameter_names(law_name);
    match params.keys().find(|k| !law_keys.contains(&k.as_str())) {
        None => Ok(()),
        Some(key) => Err(format!(
            "{}: an element takes {} and its law's ({law_name}: {})",
            crate::format::unknown_key(
                key,
                law_keys.iter().copied().chain(ELEMENT_KEYS.iter().copied())
            ),
            ELEMENT_KEYS.join(", "),
            law_keys.join(", ")
        )),
    }
}

/// The plates of a truck file's `axles` (the default two-axle truck's without one):
/// two to four axles of distinct names that can name links.
pub(crate) fn axles(names: &Option<Vec<String>>) -> Result<super::Plates, String> {
    let Some(names) = names else {
        return Ok(super::Plates::default());
    };
    if !(2..=super::MAX_AXLES).contains(&names.len()) {
        return Err(format!(
            "{} axle(s): a truck on the rig has 2 to {} axles (one plate under each wheel station, so 4 to {} plates)",
            names.len(),
            super::MAX_AXLES,
            super::MAX_PLATES
        ));
    }
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() || !n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!(
                "'{n}' cannot name an axle (letters, digits and '_': its link is NAME_axle, its plates NAME_left and NAME_right)"
            ));
        }
        if names[..i].contains(n) {
            return Err(format!("axle '{n}' is named twice"));
        }
    }
    Ok(super::Plates::of_axles(names.clone()))
}

/// One `[[constraint]]` entry of the truck file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintEntry {
    pub link: String,
    pub relative_to: String,
    pub free: Vec<Dof>,
}

/// One `[[lump]]` entry of the truck file: a body the 7-DOF half truck carries rigidly
/// with another.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LumpEntry {
    pub link: String,
    pub into: String,
    pub why: String,
}

/// The truck file (`models/truck.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TruckFile {
    pub urdf: String,
    pub gravity_m_s2: f64,
    /// The axles' names, front first (default `["front", "rear"]`): each axle's link is
    /// `NAME_axle`, its plates `plate_NAME_left` and `plate_NAME_right`.
    #[serde(default)]
    pub axles: Option<Vec<String>>,
    pub presets: Option<String>,
    pub scenarios: Option<String>,
    pub rig: Option<String>,
    #[serde(default)]
    pub element: Vec<toml::Table>,
    #[serde(default)]
    pub constraint: Vec<ConstraintEntry>,
    #[serde(default)]
    pub lump: Vec<LumpEntry>,
}
