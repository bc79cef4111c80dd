//! How a law declares itself, once: its name, its parameters (name, meaning, unit,
//! default, and its place in the law), the roles it may take (with what each role asks of
//! it). Reading a truck file's element, a law's fields, an override, the checks of single
//! values, the lists of what a role allows and the README's table of laws all follow from
//! that declaration.

use super::{ForceLaw, Law};
use crate::kinds::ElementRole;

/// One parameter of a law.
pub struct Parameter<L> {
    /// Its name in a truck file (`k`, `c_lateral`).
    pub name: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// Its unit (empty for a number without one).
    pub unit: &'static str,
    /// A note on its value (how 0 reads), or empty.
    pub note: &'static str,
    /// Its default; `None`: a truck file must give it.
    pub default: Option<f64>,
    /// Its value in the law.
    pub get: fn(&L) -> f64,
    /// Its place in the law.
    pub place: fn(&mut L) -> &mut f64,
}

/// A parameter of some law, as a list of them shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterInfo {
    /// Its name.
    pub name: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// A note on its value.
    pub note: &'static str,
    /// Its default (`None`: required).
    pub default: Option<f64>,
}

impl ParameterInfo {
    /// What it is with its unit and note: `vertical rate, N/m`.
    pub fn described(&self) -> String {
        let mut s = self.meaning.to_string();
        if !self.unit.is_empty() {
            s += ", ";
            s += self.unit;
        }
        if !self.note.is_empty() {
            s += " ";
            s += self.note;
        }
        s
    }
}

impl<L> Parameter<L> {
    /// Its description.
    pub fn info(&self) -> ParameterInfo {
        ParameterInfo {
            name: self.name,
            meaning: self.meaning,
            unit: self.unit,
            note: self.note,
            default: self.default,
        }
    }
}

/// A role a law may take, and the parameters that role asks it to give (those it carries
/// its load through: a missing one is an error, not its default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoleUse {
    /// The role.
    pub role: ElementRole,
    /// The parameters it must give in this role.
    pub requires: &'static [&'static str],
}

/// Declares a law's parameters: `"name" [field path] "meaning" "unit" = default,` (the
/// default `Some(v)`, or `None` for a parameter a truck file must give), optionally with
/// `note "..."` after the unit.
#[macro_export]
#[doc(hidden)]
macro_rules! law_parameters {
    ($law:ty; $($name:literal [$($field:tt)+] $meaning:literal $unit:literal $(note $note:literal)? = $default:expr,)*) => {
        &[$($crate::elements::Parameter::<$law> {
            name: $name,
            meaning: $meaning,
            unit: $unit,
            note: $crate::law_parameters!(@note $($note)?),
            default: $default,
            get: |l: &$law| l.$($field)+,
            place: |l: &mut $law| &mut l.$($field)+,
        },)*]
    };
    (@note $note:literal) => { $note };
    (@note) => { "" };
}

/// Errors in a law's parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// No law of this name.
    #[error("unknown law '{name}'; the laws are: {known}")]
    UnknownLaw {
        /// The name given.
        name: String,
        /// The laws.
        known: String,
    },
    /// The law has no such parameter.
    #[error("the law '{law}' has no parameter '{name}'{suggestion}; its parameters are: {known}")]
    UnknownParameter {
        /// The law.
        law: &'static str,
        /// The name given.
        name: String,
        /// ` (did you mean 'k'?)`, where a parameter is near the name.
        suggestion: String,
        /// Its parameters, described.
        known: String,
    },
    /// A parameter the law needs is not given.
    #[error("the law '{law}' needs '{name}' ({described})")]
    Missing {
        /// The law.
        law: &'static str,
        /// The parameter.
        name: &'static str,
        /// What it is.
        described: String,
    },
    /// A value is not a number.
    #[error("{name} = {value}: {described} must be a number")]
    NotANumber {
        /// The parameter.
        name: String,
        /// The value given.
        value: String,
        /// What it is.
        described: String,
    },
    /// A value is not finite.
    #[error("{name} = {value} is not finite")]
    NotFinite {
        /// The parameter.
        name: String,
        /// The value.
        value: f64,
    },
    /// A value is negative.
    #[error("{name} = {value} must not be negative")]
    Negative {
        /// The parameter.
        name: String,
        /// The value.
        value: f64,
    },
    /// An override of a field the law does not have.
    #[error("the law '{law}' has no field '{name}'; its fields are: {known}")]
    UnknownField {
        /// The law.
        law: &'static str,
        /// The field.
        name: String,
        /// Its fields, described.
        known: String,
    },
    /// A value that is wrong as such, with what the parameter is.
    #[error("{error} ({described})")]
    Value {
        /// What is wrong.
        error: Box<LawError>,
        /// What the parameter is.
        described: String,
    },
    /// The parameters do not go together (a stop without its rate, a beta of 0).
    #[error("{0}")]
    Invalid(String),
}

impl From<String> for LawError {
    fn from(problem: String) -> Self {
        LawError::Invalid(problem)
    }
}

impl From<&str> for LawError {
    fn from(problem: &str) -> Self {
        LawError::Invalid(problem.to_string())
    }
}

/// A law that declares itself: its name, its parameters, its roles; and what it checks
/// of its parameters together.
pub trait Declared: Clone + Sized + 'static {
    /// The name a truck file gives it.
    const NAME: &'static str;
    /// Its equation in a line, in the element's axes (x, y, extension z; force on the
    /// child), as the README's table of laws shows it.
    const SUMMARY: &'static str;
    /// Its parameters, once.
    const PARAMETERS: &'static [Parameter<Self>];
    /// The roles it may take.
    const ROLES: &'static [RoleUse];
    /// The law with every parameter at zero, before a truck file's values are set.
    fn blank() -> Self;
    /// Checks the parameters together (a positive length scale, a consistent pair);
    /// what a single value must be (finite, not negative) is checked for every law.
    fn check(&self) -> Result<(), LawError> {
        Ok(())
    }
    /// Checks which parameters a truck file gave together (a stop needs both its travel
    /// and its rate).
    fn check_given(_given: &dyn Fn(&str) -> bool) -> Result<(), LawError> {
        Ok(())
    }
    /// What an override of `field` to `value` changes beside it (an air spring given its
    /// rate forgets its volume), before the law is checked.
    fn after_set(&mut self, _field: &str, _value: f64) {}
    /// Its parameters that are not numbers (a file, a table), name and meaning: read by
    /// [`Declared::read_other`], shown in the table of laws.
    const OTHER: &'static [(&'static str, &'static str)] = &[];
    /// Those of [`Declared::OTHER`] that name a file, which a truck file gives relative
    /// to its own folder.
    const FILES: &'static [&'static str] = &[];
    /// Reads the parameters that are not numbers from the element's table (files already
    /// resolved against the truck file's folder).
    fn read_other(&mut self, _table: &toml::Table) -> Result<(), LawError> {
        Ok(())
    }
}

/// What every law has from its declaration, for a law behind a `dyn` reference.
pub trait Parametrised {
    /// The name a truck file gives it.
    fn name(&self) -> &'static str;
    /// Its parameters, described.
    fn parameter_infos(&self) -> Vec<ParameterInfo>;
    /// Its parameters with their values.
    fn fields(&self) -> Vec<super::Field>;
    /// Changes a parameter (an override); an unknown field, a bad value or one that the
    /// law's check refuses is refused, and the law is left as it was.
    fn set(&mut self, field: &str, value: f64) -> Result<(), LawError>;
    /// Checks the parameters together.
    fn check_all(&self) -> Result<(), LawError>;
}

impl<L: Declared> Parametrised for L {
    fn name(&self) -> &'static str {
        L::NAME
    }

    fn parameter_infos(&self) -> Vec<ParameterInfo> {
        L::PARAMETERS.iter().map(Parameter::info).collect()
    }

    fn fields(&self) -> Vec<super::Field> {
        L::PARAMETERS
            .iter()
            .map(|p| super::Field {
                name: p.name,
                value: (p.get)(self),
                meaning: p.meaning,
                unit: p.unit,
                note: p.note,
            })
            .collect()
    }

    fn set(&mut self, field: &str, value: f64) -> Result<(), LawError> {
        let Some(p) = L::PARAMETERS.iter().find(|p| p.name == field) else {
            return Err(LawError::UnknownField {
                law: L::NAME,
                name: field.to_string(),
                known: describe(&self.parameter_infos()),
            });
        };
        let v = finite_non_negative(field, value).map_err(|e| LawError::Value {
            error: Box::new(e),
            described: p.info().described(),
        })?;
        let old = self.clone();
        *(p.place)(self) = v;
        self.after_set(field, v);
        self.check().inspect_err(|_| *self = old)
    }

    fn check_all(&self) -> Result<(), LawError> {
        self.check()
    }
}

/// `name (meaning, unit), ...` of parameters.
pub fn describe(parameters: &[ParameterInfo]) -> String {
    parameters
        .iter()
        .map(|p| format!("{} ({})", p.name, p.described()))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) fn finite_non_negative(name: &str, v: f64) -> Result<f64, LawError> {
    if !v.is_finite() {
        Err(LawError::NotFinite {
            name: name.to_string(),
            value: v,
        })
    } else if v < 0.0 {
        Err(LawError::Negative {
            name: name.to_string(),
            value: v,
        })
    } else {
        Ok(v)
    }
}

/// A law of the list: its name, how it is read, what it has.
#[derive(Clone, Copy)]
pub struct LawEntry {
    /// Its name.
    pub name: &'static str,
    /// Its equation in a line.
    pub summary: &'static str,
    /// Reads it from a truck file's element.
    pub parse: fn(&toml::Table) -> Result<Law, LawError>,
    /// Its parameters.
    pub parameters: fn() -> Vec<ParameterInfo>,
    /// The roles it may take.
    pub roles: &'static [RoleUse],
    /// Its parameters that are not numbers, name and meaning.
    pub other: &'static [(&'static str, &'static str)],
    /// Those that name a file (relative to the truck file).
    pub files: &'static [&'static str],
}

impl std::fmt::Debug for LawEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LawEntry")
            .field("name", &self.name)
            .finish()
    }
}

/// The entry of a declared law.
pub const fn entry<L: Declared + ForceLaw>() -> LawEntry {
    LawEntry {
        name: L::NAME,
        summary: L::SUMMARY,
        parse: parse::<L>,
        parameters: || L::PARAMETERS.iter().map(Parameter::info).collect(),
        roles: L::ROLES,
        other: L::OTHER,
        files: L::FILES,
    }
}

/// Reads a declared law from a truck file's element: every parameter given (a finite
/// number, not negative) or its default; a parameter the law does not have, or a
/// required one missing, is refused; then the law's own checks.
pub fn parse<L: Declared + ForceLaw>(table: &toml::Table) -> Result<Law, LawError> {
    let infos: Vec<ParameterInfo> = L::PARAMETERS.iter().map(Parameter::info).collect();
    for key in table.keys() {
        if !L::PARAMETERS.iter().any(|p| p.name == key) && !L::OTHER.iter().any(|o| o.0 == key) {
            let mut known = describe(&infos);
            for (name, meaning) in L::OTHER {
                known += &format!(", {name} ({meaning})");
            }
            let suggestion = crate::format::nearest(
                key,
                L::PARAMETERS
                    .iter()
                    .map(|p| p.name)
                    .chain(L::OTHER.iter().map(|o| o.0)),
            )
            .map(|k| format!(" (did you mean '{k}'?)"))
            .unwrap_or_default();
            return Err(LawError::UnknownParameter {
                law: L::NAME,
                name: key.clone(),
                suggestion,
                known,
            });
        }
    }
    let mut law = L::blank();
    law.read_other(table)?;
    for p in L::PARAMETERS {
        let v = match table.get(p.name) {
            Some(toml::Value::Float(v)) => finite_non_negative(p.name, *v)?,
            Some(toml::Value::Integer(v)) => finite_non_negative(p.name, *v as f64)?,
            Some(other) => {
                return Err(LawError::NotANumber {
                    name: p.name.to_string(),
                    value: other.to_string(),
                    described: p.info().described(),
                });
            }
            None => p.default.ok_or_else(|| LawError::Missing {
                law: L::NAME,
                name: p.name,
                described: p.info().described(),
            })?,
        };
        *(p.place)(&mut law) = v;
    }
    L::check_given(&|name| table.contains_key(name))?;
    law.check()?;
    Ok(Law::new(law))
}

/// The README's table of laws: a row per law with its equation, its parameters (a
/// required one bold, the others with their default) and the roles it may take (with the
/// parameters each requires).
pub fn markdown_table(laws: &[LawEntry]) -> String {
    let mut s = String::from(
        "| law | equation (element axes: x, y, extension z; force on the child) | parameters (default) | roles (what each requires) |\n|---|---|---|---|\n",
    );
    for l in laws {
        let mut params: Vec<String> = (l.parameters)()
            .iter()
            .map(|p| match p.default {
                None => format!("**`{}`** {}", p.name, p.described()),
                Some(d) => format!("`{}` {} ({})", p.name, p.described(), format_default(d)),
            })
            .collect();
        params.extend(
            l.other
                .iter()
                .map(|(name, meaning)| format!("`{name}` {meaning}")),
        );
        let roles: Vec<String> = l
            .roles
            .iter()
            .map(|r| {
                if r.requires.is_empty() {
                    format!("`{}`", r.role.as_str())
                } else {
                    format!("`{}` ({})", r.role.as_str(), r.requires.join(", "))
                }
            })
            .collect();
        s += &format!(
            "| `{}` | {} | {} | {} |\n",
            l.name,
            l.summary,
            params.join("; "),
            roles.join(", ")
        );
    }
    s
}

fn format_default(v: f64) -> String {
    if v.is_infinite() {
        "none".into()
    } else {
        format!("{v}")
    }
}
