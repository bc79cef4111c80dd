//! Overrides: `NAME.FIELD=VALUE` on an element, a group of elements or a link, applied
//! to the description so that every model sees them (`--set`, a scene's `[set]`, a
//! preset, a design scenario).

use super::Truck;
use super::error::ModelError;

/// The fields of a link that an override may set, with their meaning and unit.
pub const LINK_FIELDS: [(&str, &str); 4] = [
    ("mass", "mass, kg"),
    ("ixx", "roll inertia about the CG, kg m^2"),
    ("iyy", "pitch inertia about the CG, kg m^2"),
    ("izz", "yaw inertia about the CG, kg m^2"),
];

/// Whether a model sees `field` of element `e`: a field of its law, and not a locator's
/// rate, damping or stop (a locator only holds a body in place).
fn field_used(e: &super::ForceElement, field: &str) -> bool {
    e.law.fields().iter().any(|f| f.name == field)
        && !(e.role == super::ElementRole::Locator
            && ["k", "c", "travel_m", "stop_k", "stop_progression_m"].contains(&field))
}

/// A field an override may set (`TARGET.FIELD`), with its value in the truck as built.
#[derive(Debug, Clone, PartialEq)]
pub struct Settable {
    /// `GROUP.FIELD`, `ELEMENT.FIELD` or `LINK.FIELD`, as `--set` takes it.
    pub key: String,
    /// Its value (a group's: its first member's), in its unit.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// What it is.
    pub meaning: String,
}

/// Every field `--set` accepts on a truck with a finite value: each element group's (a
/// group of one is its element), each element's of a group of more, each moving link's
/// mass and inertias. Setting a group sets all its members.
pub fn settable(truck: &Truck) -> Vec<Settable> {
    let mut out = Vec::new();
    let mut add = |target: &str, e: &super::ForceElement, what: &str| {
        for f in e.law.fields() {
            if f.value.is_finite() && field_used(e, f.name) {
                out.push(Settable {
                    key: format!("{target}.{}", f.name),
                    value: f.value,
                    unit: f.unit,
                    meaning: format!("{what}: {}", f.meaning),
                });
            }
        }
    };
    for g in truck.groups() {
        if let Some(e) = truck.group(g).next() {
            add(g, e, &format!("element group '{g}'"));
        }
    }
    for e in &truck.elements {
        if truck.group(&e.group).count() > 1 {
            add(&e.name, e, &format!("element '{}'", e.name));
        }
    }
    for b in truck.bodies.iter().filter(|b| b.role.is_dynamic()) {
        let values = [
            b.mass_kg,
            b.inertia_kg_m2[(0, 0)],
            b.inertia_kg_m2[(1, 1)],
            b.inertia_kg_m2[(2, 2)],
        ];
        for ((field, described), value) in LINK_FIELDS.iter().zip(values) {
            let (meaning, unit) = described.rsplit_once(", ").unwrap_or((described, ""));
            out.push(Settable {
                key: format!("{}.{field}", b.name),
                value,
                unit: if unit == "kg" { "kg" } else { "kg m^2" },
                meaning: format!("link '{}': {meaning}", b.name),
            });
        }
    }
    out
}

/// One override: set `field` of `target` (an element, a group or a link) to `value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Element name, group name or link name.
    pub target: String,
    /// Field name: a parameter of the element's law, or one of [`LINK_FIELDS`].
    pub field: String,
    /// The new value, in the field's unit.
    pub value: f64,
    /// Where the override came from, for messages (`--set`, a file name).
    pub origin: String,
}

impl Override {
    /// Parses `NAME.FIELD=VALUE`.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ModelError> {
        let bad = |problem: String| ModelError::BadOverride {
            origin: origin.to_string(),
            text: text.to_string(),
            problem,
        };
        let (key, value) = text.split_once('=').ok_or_else(|| {
            bad("expected NAME.FIELD=VALUE, e.g. cabin_mount_front.k=25000".into())
        })?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| bad(format!("'{}' is not a number", value.trim())))?;
        Self::from_key(key.trim(), value, origin)
    }

    /// Parses a list of `NAME.FIELD=VALUE` texts from one origin (the `--set` options of one
    /// command): a field given twice is refused, naming both values (which would win is
    /// not for the tool to guess).
    pub fn parse_all(texts: &[String], origin: &str) -> Result<Vec<Self>, ModelError> {
        let mut out: Vec<Override> = Vec::with_capacity(texts.len());
        for text in texts {
            let o = Self::parse(text, origin)?;
            if let Some(first) = out
                .iter()
                .find(|p| p.target == o.target && p.field == o.field)
            {
                return Err(ModelError::BadOverride {
                    origin: origin.to_string(),
                    text: text.clone(),
                    problem: format!(
                        "{}.{} is given twice ({} and {}): give each field once",
                        o.target, o.field, first.value, o.value
                    ),
                });
            }
            out.push(o);
        }
        Ok(out)
    }

    /// Builds an override from `NAME.FIELD` and a value.
    pub fn from_key(key: &str, value: f64, origin: &str) -> Result<Self, ModelError> {
        let (target, field) = key
            .rsplit_once('.')
            .ok_or_else(|| ModelError::BadOverride {
                origin: origin.to_string(),
                text: format!("{key}={value}"),
                problem: "expected NAME.FIELD, e.g. cabin_mount_front.k".into(),
            })?;
        Ok(Override {
            target: target.to_string(),
            field: field.to_string(),
            value,
            origin: origin.to_string(),
        })
    }

    /// The override as written.
    pub fn text(&self) -> String {
        format!("{}.{}={}", self.target, self.field, self.value)
    }

    fn error(&self, problem: String) -> ModelError {
        ModelError::BadOverride {
            origin: self.origin.clone(),
            text: self.text(),
            problem,
        }
    }

    /// Applies the override to a truck. The value must be finite; rates and dampings
    /// must not be negative; masses and inertias must be positive.
    pub fn apply(&self, truck: &mut Truck) -> Result<(), ModelError> {
        if !self.value.is_finite() {
            return Err(self.error("the value must be a finite number".into()));
        }
        let is_element = truck
            .elements
            .iter()
            .any(|e| e.name == self.target || e.group == self.target);
        if is_element {
            for e in truck
                .elements
                .iter_mut()
                .filter(|e| e.name == self.target || e.group == self.target)
            {
                let fields = e.law.fields();
                if !field_used(e, &self.field) {
                    return Err(self.error(format!(
                        "element '{}' (a {} with the law '{}') has no field '{}': it does not use {}, so no model would see this override; its fields are: {}",
                        e.name,
                        e.role.as_str(),
                        e.law.name(),
                        self.field,
                        self.field,
                        fields
                            .iter()
                            .map(|f| format!("{} ({})", f.name, f.described()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
                e.law
                    .set(&self.field, self.value)
                    .map_err(|p| self.error(p.to_string()))?;
            }
            return Ok(());
        }
        if let Some(body) = truck.bodies.iter_mut().find(|b| b.name == self.target) {
            if !body.role.is_dynamic() {
                return Err(self.error(format!(
                    "link '{}' is moved by the rig; its mass and inertia play no part",
                    self.target
                )));
            }
            if self.value <= 0.0 {
                return Err(self.error(format!(
                    "{} must be positive",
                    describe(&LINK_FIELDS, &self.field)
                )));
            }
            match self.field.as_str() {
                "mass" => body.mass_kg = self.value,
                "ixx" => body.inertia_kg_m2[(0, 0)] = self.value,
                "iyy" => body.inertia_kg_m2[(1, 1)] = self.value,
                "izz" => body.inertia_kg_m2[(2, 2)] = self.value,
                other => {
                    return Err(self.error(format!(
                        "a link has no field '{other}'; the fields are: {}",
                        list(&LINK_FIELDS)
                    )));
                }
            }
            return Ok(());
        }
        let mut names = truck.groups();
        names.extend(truck.elements.iter().map(|e| e.name.as_str()));
        names.dedup();
        Err(self.error(format!(
            "no element, group or link is named '{}'; the groups and elements are: {}; the links are: {}",
            self.target,
            names.join(", "),
            truck
                .bodies
                .iter()
                .filter(|b| b.role.is_dynamic())
                .map(|b| b.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )))
    }
}

fn list(fields: &[(&str, &str)]) -> String {
    fields
        .iter()
        .map(|(f, d)| format!("{f} ({d})"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn describe(fields: &[(&str, &str)], field: &str) -> String {
    fields
        .iter()
        .find(|(f, _)| *f == field)
        .map(|(f, d)| format!("{f} ({d})"))
        .unwrap_or_else(|| field.to_string())
}
