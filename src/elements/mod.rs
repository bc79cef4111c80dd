//! Force laws: one file per law, each stating its equation, and for a state (deflection
//! and rate in the element's axes, with the element's static preload) its force, its
//! stored energy, and its tangent stiffness and damping at the design geometry (what the
//! 7-DOF derivation and the 3D linearisation use, so that both are linearisations of the
//! simulated truck).
//!
//! An element's axes are its parent's at the attachment, with z along the element's
//! extension (positive when the attachment points part): `x` fore-aft, `y` lateral, `z`
//! extension, m. Forces act on the child along these axes (`z` positive pushes the points
//! apart), N. A torsion law acts about `x` (twist, rad; torque, N m).
//!
//! A truck file names each element's `law` and gives its parameters beside it. A new law
//! is one file here and one line in [`LAWS`].

mod air_spring;
mod damper;
mod end_stop;
mod friction;
mod leaf_spring;
mod preload;
mod spring_damper;
mod stop;
mod torsion_bar;
mod tyre;

use std::fmt;

use nalgebra::{Matrix3, Vector3};

pub use air_spring::{ATMOSPHERE_PA, AirSpring};
pub use damper::Damper;
pub use end_stop::EndStop;
pub use friction::{Friction, friction_after};
pub use leaf_spring::LeafSpring;
pub use preload::{PreloadGeometry, preload_geometric_forces};
pub use spring_damper::SpringDamper;
pub use stop::ProgressiveStop;
pub use torsion_bar::TorsionBar;
pub use tyre::Tyre;

/// A law's constructor from the parameters of a truck file's element.
type Parser = fn(&Params) -> Result<Box<dyn ForceLaw>, String>;

/// Every law, by the name a truck file gives it.
pub const LAWS: &[(&str, Parser)] = &[
    ("spring_damper", spring_damper::parse),
    ("tyre", tyre::parse),
    ("torsion_bar", torsion_bar::parse),
    ("damper", damper::parse),
    ("air_spring", air_spring::parse),
    ("leaf_spring", leaf_spring::parse),
    ("friction", friction::parse),
    ("end_stop", end_stop::parse),
];

/// What a law acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Translation of the child's attachment point relative to the parent (3 axes).
    Translation,
    /// Rotation of the child relative to the parent about the parent's x axis.
    Torsion,
}

/// The state of an element at one instant, in its own axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawInput {
    /// Deflection from the design geometry: `x`, `y`, extension (m); twist in `x` (rad).
    pub deflection: Vector3<f64>,
    /// Its rate, m/s (rad/s).
    pub rate: Vector3<f64>,
}

/// What a law gives for a state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawOutput {
    /// Force on the child in the element's axes, preload included, N (torque, N m).
    pub force: Vector3<f64>,
    /// Stored (elastic) energy relative to the design geometry, the preload's part
    /// included (`-P . d + ...`), J. Its negative gradient is the conservative part of the
    /// force; the rest is dissipated.
    pub stored_energy_j: f64,
    /// Whether the element carries load: false for a tyre off its plate.
    pub engaged: bool,
}

/// Tangent stiffness and damping at the design geometry, at rest, in the element's axes:
/// `dF = -K dd - C dv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// N/m (N m/rad).
    pub stiffness: Matrix3<f64>,
    /// N s/m (N m s/rad).
    pub damping: Matrix3<f64>,
}

/// Which of a law's nonlinearities the model keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LawOptions {
    /// A tyre pushes but cannot pull (off: a bilateral spring).
    pub one_sided: bool,
    /// Bump stops act beyond their travel (off: none).
    pub stops: bool,
}

impl Default for LawOptions {
    fn default() -> Self {
        LawOptions {
            one_sided: true,
            stops: true,
        }
    }
}

/// One parameter of a law: its name in the truck file, its value, what it is (with unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Name (`k`, `c_lateral`, ...).
    pub name: &'static str,
    /// Value in its unit.
    pub value: f64,
    /// Meaning and unit.
    pub meaning: &'static str,
}

/// A force law. Immutable: a law with an internal state (friction) keeps it in the slice
/// the simulation owns for it (`state_len` values).
///
/// A law lists its parameters once, as [`Spec`]s with their values and their places in
/// the same order; reading them as fields and changing one (an override) follow from that.
pub trait ForceLaw: fmt::Debug + Send + Sync + CloneLaw {
    /// The name a truck file gives it.
    fn name(&self) -> &'static str;
    /// What it acts on (a translation, unless it is a torsion law).
    fn motion(&self) -> Motion {
        Motion::Translation
    }
    /// Its parameters' specifications: name, meaning with unit, default.
    fn specs(&self) -> &'static [Spec];
    /// Its parameters' values, in the order of [`ForceLaw::specs`].
    fn parameter_values(&self) -> Vec<f64>;
    /// Its parameters' places, in the order of [`ForceLaw::specs`].
    fn parameter_slots(&mut self) -> Vec<&mut f64>;
    /// Checks the parameters together (a positive length scale, a consistent pair);
    /// what a single value must be (finite, not negative) is checked for every law.
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
    /// Its parameters.
    fn fields(&self) -> Vec<Field> {
        fields(self.specs(), &self.parameter_values())
    }
    /// Changes a parameter (an override); an unknown field, a bad value or one that
    /// [`ForceLaw::check`] refuses is refused, and the law is left as it was.
    fn set(&mut self, field: &str, value: f64) -> Result<(), String> {
        let (name, specs) = (self.name(), self.specs());
        let Some(i) = specs.iter().position(|(n, _, _)| *n == field) else {
            return set_field(name, specs, &mut self.parameter_slots(), field, value);
        };
        let old = *self.parameter_slots()[i];
        set_field(name, specs, &mut self.parameter_slots(), field, value)?;
        self.check()
            .inspect_err(|_| *self.parameter_slots()[i] = old)
    }
    /// Force, stored energy and engagement at a state, with the element's static preload
    /// (force on the child at the design geometry, element axes).
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput;
    /// Tangent stiffness and damping at the design geometry, at rest (where the truck is
    /// in static equilibrium), carrying `preload`.
    fn tangent(&self, preload: &Vector3<f64>) -> Tangent;
    /// Travel from the design position to a bump stop along the extension, each way, m.
    fn travel_m(&self) -> Option<f64> {
        None
    }
    /// The bump stop along the extension, if the law has one that acts (its travel, its
    /// initial rate and progression): what the step's stability is judged by.
    fn stop(&self) -> Option<ProgressiveStop> {
        None
    }
    /// Whether it can carry a static load (a spring can; a damper cannot, so a group of
    /// dampers alone is no load path).
    fn carries_load(&self) -> bool {
        true
    }
    /// Whether the law is linear apart from its stops and a tyre's lift-off (which are
    /// effects of their own): its force is then exactly its tangent's. A law with
    /// friction, a gas law or a damper's asymmetric or digressive curve is not; with the
    /// 3D truck's `nonlinear_laws` off it acts as its tangent.
    fn is_linear(&self) -> bool {
        true
    }
    /// Values of internal state the law needs per element.
    fn state_len(&self) -> usize {
        0
    }
}

/// A boxed copy of a law (every law that is `Clone` has it).
pub trait CloneLaw {
    /// A copy.
    fn clone_box(&self) -> Box<dyn ForceLaw>;
}

impl<T: ForceLaw + Clone + 'static> CloneLaw for T {
    fn clone_box(&self) -> Box<dyn ForceLaw> {
        Box::new(self.clone())
    }
}

/// A force law of an element (a boxed [`ForceLaw`] that can be cloned and compared).
#[derive(Debug)]
pub struct Law(Box<dyn ForceLaw>);

impl Clone for Law {
    fn clone(&self) -> Self {
        Law(self.0.clone_box())
    }
}

impl PartialEq for Law {
    fn eq(&self, other: &Self) -> bool {
        self.0.name() == other.0.name() && self.0.fields() == other.0.fields()
    }
}

impl std::ops::Deref for Law {
    type Target = dyn ForceLaw;
    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

impl std::ops::DerefMut for Law {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut *self.0
    }
}

impl Law {
    /// Wraps a law.
    pub fn new(law: impl ForceLaw + 'static) -> Self {
        Law(Box::new(law))
    }

    /// The law of a name with its parameters from a truck file's element; an unknown law,
    /// an unknown, missing or bad parameter is refused with what is allowed.
    pub fn parse(name: &str, table: &toml::Table) -> Result<Self, String> {
        let Some((law, parse)) = LAWS.iter().find(|(n, _)| *n == name) else {
            return Err(format!(
                "unknown law '{name}'; the laws are: {}",
                LAWS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            ));
        };
        let params = Params { law, table };
        Ok(Law(parse(&params)?))
    }

    /// The value of a parameter.
    pub fn get(&self, field: &str) -> Option<f64> {
        self.fields()
            .into_iter()
            .find(|f| f.name == field)
            .map(|f| f.value)
    }

    /// The vertical (extension) tangent rate and damping at the design geometry with
    /// preload `p` along the extension: what the half truck's k and c are, N/m and N s/m.
    pub fn vertical_tangent(&self, p: f64) -> (f64, f64) {
        let t = self.tangent(&Vector3::new(0.0, 0.0, p));
        (t.stiffness[(2, 2)], t.damping[(2, 2)])
    }
}

/// A law's parameter specification: name, meaning with unit, default (`None`: required).
pub type Spec = (&'static str, &'static str, Option<f64>);

/// The parameters of one element in a truck file, read against a law's [`Spec`]s.
#[derive(Debug)]
pub struct Params<'a> {
    law: &'static str,
    table: &'a toml::Table,
}

impl Params<'_> {
    /// Every parameter of `specs`, in order: a given value (a finite number), else the
    /// default; a parameter the law does not have, or a required one missing, is refused.
    pub fn read(&self, specs: &[Spec]) -> Result<Vec<f64>, String> {
        for key in self.table.keys() {
            if !specs.iter().any(|(n, _, _)| n == key) {
                return Err(format!(
                    "the law '{}' has no parameter '{key}'; its parameters are: {}",
                    self.law,
                    describe(specs)
                ));
            }
        }
        specs
            .iter()
            .map(|(name, meaning, default)| match self.table.get(*name) {
                Some(toml::Value::Float(v)) => finite_non_negative(name, *v),
                Some(toml::Value::Integer(v)) => finite_non_negative(name, *v as f64),
                Some(other) => Err(format!("{name} = {other}: {meaning} must be a number")),
                None => default
                    .ok_or_else(|| format!("the law '{}' needs '{name}' ({meaning})", self.law)),
            })
            .collect()
    }

    /// Whether a parameter is given.
    pub fn has(&self, name: &str) -> bool {
        self.table.contains_key(name)
    }
}

fn finite_non_negative(name: &str, v: f64) -> Result<f64, String> {
    if !v.is_finite() {
        Err(format!("{name} = {v} is not finite"))
    } else if v < 0.0 {
        Err(format!("{name} = {v} must not be negative"))
    } else {
        Ok(v)
    }
}

/// `name (meaning), ...` of specs.
pub fn describe(specs: &[Spec]) -> String {
    specs
        .iter()
        .map(|(n, m, _)| format!("{n} ({m})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Sets field `field` of a law with specs `specs`, whose values are `slots` in the same
/// order: refused for an unknown field or a negative or non-finite value.
pub(crate) fn set_field(
    law: &str,
    specs: &[Spec],
    slots: &mut [&mut f64],
    field: &str,
    value: f64,
) -> Result<(), String> {
    let Some(i) = specs.iter().position(|(n, _, _)| *n == field) else {
        return Err(format!(
            "the law '{law}' has no field '{field}'; its fields are: {}",
            describe(specs)
        ));
    };
    *slots[i] = finite_non_negative(field, value).map_err(|e| format!("{e} ({})", specs[i].1))?;
    Ok(())
}

/// Fields of a law from its specs and values.
pub(crate) fn fields(specs: &[Spec], values: &[f64]) -> Vec<Field> {
    specs
        .iter()
        .zip(values)
        .map(|((name, meaning, _), v)| Field {
            name,
            value: *v,
            meaning,
        })
        .collect()
}

/// A diagonal matrix of three values.
pub(crate) fn diagonal(v: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(v))
}
