//! Checks of a whole truck: every value finite, masses and inertias physical, every
//! element between two existing, distinct links, every link the models need present.

use std::collections::HashSet;

use super::body::BodyRole;
use super::element::ElementRole;
use super::error::ModelError;
use super::{Truck, links};

/// The gravity at the Earth's surface lies within this range, m/s^2 (9.764 at the
/// equator's highest peaks to 9.834 at the poles).
const EARTH_GRAVITY_M_S2: (f64, f64) = (9.76, 9.84);

/// Legal but implausible values of a truck description.
pub(crate) fn warnings(t: &Truck) -> Vec<String> {
    let mut out = Vec::new();
    // An element whose law gives no force at all.
    for e in &t.elements {
        let zero = |fields: &[&str]| fields.iter().all(|f| e.law.get(f) == Some(0.0));
        let idle = match e.law.name() {
            "friction" => zero(&["friction_n"]),
            "torsion_bar" => zero(&["k_roll", "c_roll"]),
            _ => false,
        };
        if idle {
            out.push(format!(
                "{}: element '{}' ({}) gives no force: its {} is zero",
                t.truck_file.display(),
                e.name,
                e.law.name(),
                if e.law.name() == "friction" {
                    "friction_n"
                } else {
                    "rate k_roll and damping c_roll"
                }
            ));
        }
    }
    out.extend(super::plausible::warnings(t));
    let g = t.gravity_m_s2;
    if g < EARTH_GRAVITY_M_S2.0 || g > EARTH_GRAVITY_M_S2.1 {
        out.push(format!(
            "{}: gravity_m_s2 = {g} is not the Earth's ({} to {} m/s^2)",
            t.truck_file.display(),
            EARTH_GRAVITY_M_S2.0,
            EARTH_GRAVITY_M_S2.1
        ));
    }
    out
}

pub(crate) fn truck(t: &Truck) -> Result<(), ModelError> {
    gravity(t)?;
    links_present(t)?;
    bodies(t)?;
    elements(t)?;
    super::stations::check(t)?;
    groups_carry_load(t)?;
    others_held(t)?;
    lumps(t)?;
    constraints(t)?;
    super::plausible::refusals(t)?;
    Ok(())
}

/// The gravity the truck stands under.
fn gravity(t: &Truck) -> Result<(), ModelError> {
    let file = &t.truck_file;
    if !(t.gravity_m_s2.is_finite() && t.gravity_m_s2 > 0.0) {
        return Err(ModelError::Syntax {
            path: file.clone(),
            message: format!(
                "gravity_m_s2 = {}: the truck stands on the rig under gravity; it must be a positive, finite number (9.81 on Earth)",
                t.gravity_m_s2
            ),
        });
    }
    Ok(())
}

/// Every link the models need, by name.
fn links_present(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    let all = links::all(&t.plates);
    for name in &all {
        if t.body(name).is_none() {
            // Axle links the truck file's `axles` does not name: the likely cause.
            let unnamed: Vec<&str> = t
                .bodies
                .iter()
                .map(|b| b.name.as_str())
                .filter(|b| b.ends_with("_axle") && !all.iter().any(|a| a == b))
                .collect();
            let hint = if unnamed.is_empty() {
                String::new()
            } else {
                format!(
                    "; the URDF has the axle links {}: name the truck's axles, front first, in the truck file's `axles = [...]` (without it a truck has two, front and rear)",
                    unnamed.join(", ")
                )
            };
            return Err(ModelError::MissingLink {
                path: urdf.clone(),
                link: name.to_string(),
                needed_by: format!(
                    "both models need it (the links they read: {}){hint}",
                    all.join(", ")
                ),
            });
        }
    }
    Ok(())
}

/// Every body: a finite pose, a physical mass and inertia.
fn bodies(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    for b in &t.bodies {
        let bad = |problem: String| ModelError::BadLink {
            path: urdf.clone(),
            line: b.urdf_line,
            link: b.name.clone(),
            problem: if t.variant.overrides.is_empty() {
                problem
            } else {
                problem + " (after overrides)"
            },
        };
        let pose_finite = b
            .vehicle_from_link
            .translation
            .vector
            .iter()
            .all(|v| v.is_finite())
            && b.vehicle_from_link
                .rotation
                .coords
                .iter()
                .all(|v| v.is_finite())
            && b.cg_m.iter().all(|v| v.is_finite());
        if !pose_finite {
            return Err(bad("its pose or centre of gravity is not finite".into()));
        }
        if !(b.mass_kg.is_finite() && b.mass_kg >= 0.0) {
            return Err(bad(format!(
                "mass {} kg must be a finite, non-negative number",
                b.mass_kg
            )));
        }
        if !b.role.is_dynamic() {
            continue;
        }
        if !(b.mass_kg.is_finite() && b.mass_kg > 0.0) {
            return Err(bad(format!(
                "mass {} kg must be positive and finite (a missing <inertial> reads as zero)",
                b.mass_kg
            )));
        }
        let i = b.inertia_kg_m2;
        if !i.iter().all(|v| v.is_finite()) {
            return Err(bad("its inertia is not finite".into()));
        }
        let eig = i.symmetric_eigen().eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        if lo <= 0.0 {
            return Err(bad(format!(
                "inertia is not positive definite (principal moments {:.4}, {:.4}, {:.4} kg m^2)",
                eig[0], eig[1], eig[2]
            )));
        }
        let sum = eig.sum();
        if hi > sum - hi + 1e-9 * sum {
            return Err(bad(format!(
                "inertia is not physical: the largest principal moment {hi:.4} kg m^2 exceeds the sum of the other two ({:.4} kg m^2)",
                sum - hi
            )));
        }
    }
    Ok(())
}

/// Every element: declared once, between two existing, distinct links, as its role connects them.
fn elements(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    let file = &t.truck_file;
    let mut seen = HashSet::new();
    for e in &t.elements {
        let bad = |problem: String| ModelError::BadElement {
            path: file.clone(),
            line: e.line,
            element: e.name.clone(),
            problem,
        };
        if !seen.insert(e.name.as_str()) {
            return Err(bad("declared twice".into()));
        }
        for link in [&e.parent, &e.child] {
            if t.body(link).is_none() {
                return Err(bad(format!(
                    "link '{link}' does not exist in {}",
                    urdf.display()
                )));
            }
        }
        if e.parent == e.child {
            return Err(bad(format!("connects link '{}' to itself", e.parent)));
        }
        if e.role == ElementRole::FrameTorsion && e.law.get("k_roll") == Some(0.0) {
            return Err(bad(
                "k_roll = 0: a frame of two parts with no torsion rate between them falls apart in roll; give the frame's torsion rate (N m/rad)".into(),
            ));
        }
        if !(e.parent_point_m.iter().chain(e.child_point_m.iter())).all(|v| v.is_finite()) {
            return Err(bad("an attachment point is not finite".into()));
        }
        let role_of = |l: &str| t.body(l).map(|b| b.role);
        if e.role == ElementRole::Tyre {
            let plate = [&e.parent, &e.child]
                .iter()
                .filter(|l| matches!(role_of(l), Some(BodyRole::Plate(_))))
                .count();
            let axle = [&e.parent, &e.child]
                .iter()
                .filter(|l| matches!(role_of(l), Some(BodyRole::Axle(_))))
                .count();
            let parent_is_plate = matches!(role_of(&e.parent), Some(BodyRole::Plate(_)));
            if plate != 1 || axle != 1 || !parent_is_plate {
                return Err(bad(
                    "a tyre must connect a shaker plate (parent) and an axle (child)".into(),
                ));
            }
        } else if [&e.parent, &e.child]
            .iter()
            .any(|l| matches!(role_of(l), Some(BodyRole::Plate(_))))
        {
            return Err(bad(format!(
                "only tyres may touch the plates; this is a {}",
                e.role.as_str()
            )));
        } else if e.role != ElementRole::Locator
            && [&e.parent, &e.child]
                .iter()
                .any(|l| matches!(role_of(l), Some(BodyRole::Ground)))
        {
            return Err(bad(format!(
                "only a locator (the rig's restraint) may hold a body to the ground; this is a {}",
                e.role.as_str()
            )));
        } else if matches!(role_of(&e.child), Some(BodyRole::Ground)) {
            return Err(bad(
                "the ground must be a locator's parent, not its child".into()
            ));
        }
    }
    Ok(())
}

/// A load-carrying group in which no element has a vertical rate carries nothing: the truck has no static equilibrium.
fn groups_carry_load(t: &Truck) -> Result<(), ModelError> {
    let file = &t.truck_file;
    // A load-carrying group in which no element has a vertical rate carries nothing: the
    // truck has no static equilibrium.
    for g in t.groups() {
        let members: Vec<_> = t.group(g).collect();
        if members.iter().all(|e| e.role.is_vertical_spring())
            && members.iter().any(|e| e.law.carries_load())
            && members.iter().all(|e| e.vertical_rates().0 == 0.0)
        {
            let e = members[0];
            return Err(ModelError::BadElement {
                path: file.clone(),
                line: e.line,
                element: e.name.clone(),
                problem: format!(
                    "every element of group '{g}' has k = 0: nothing carries the truck's load through this {} (the truck would have no static equilibrium){}",
                    e.role.as_str(),
                    if t.variant.overrides.is_empty() {
                        ""
                    } else {
                        " (after overrides)"
                    }
                ),
            });
        }
    }
    Ok(())
}

/// Another body must be held by something: an element or a guide on a parent.
fn others_held(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    // Another body must be held by something: an element or a guide on a parent.
    for b in t.bodies.iter().filter(|b| b.role == BodyRole::Other) {
        let held = t
            .elements
            .iter()
            .any(|e| e.parent == b.name || e.child == b.name)
            || t.guide(&b.name).is_some();
        if !held {
            return Err(ModelError::BadLink {
                path: urdf.clone(),
                line: b.urdf_line,
                link: b.name.clone(),
                problem: "no force element acts on it and no guide holds it: it would fall off the truck (connect it with an [[element]], or give it a fixed, revolute or prismatic joint)".into(),
            });
        }
    }
    Ok(())
}

/// Every lump of another body into one of the half truck's, once.
fn lumps(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    let file = &t.truck_file;
    for l in &t.lumps {
        let bad = |problem: String| ModelError::BadElement {
            path: file.clone(),
            line: None,
            element: format!("lump of {}", l.link),
            problem,
        };
        let role = |name: &str| {
            t.body(name).map(|b| b.role).ok_or_else(|| {
                bad(format!(
                    "link '{name}' does not exist in {}",
                    urdf.display()
                ))
            })
        };
        if role(&l.link)? != BodyRole::Other {
            return Err(bad(format!(
                "'{}' has a coordinate of its own in the half truck; only another body (engine, frame part, seat frame) is lumped",
                l.link
            )));
        }
        if matches!(
            role(&l.into)?,
            BodyRole::Other | BodyRole::Ground | BodyRole::Plate(_)
        ) {
            let mut bodies: Vec<String> = vec![links::CHASSIS.into(), links::CABIN.into()];
            bodies.extend(t.plates.axles().iter().map(|a| links::axle(a)));
            bodies.extend([links::DRIVER_SEAT.into(), links::CODRIVER_SEAT.into()]);
            return Err(bad(format!(
                "'{}' is not one of the half truck's bodies ({})",
                l.into,
                bodies.join(", ")
            )));
        }
        if t.lumps.iter().filter(|m| m.link == l.link).count() > 1 {
            return Err(bad("lumped twice".into()));
        }
    }
    Ok(())
}

/// Every guide between existing links.
fn constraints(t: &Truck) -> Result<(), ModelError> {
    let urdf = &t.urdf_file;
    let file = &t.truck_file;
    for c in &t.constraints {
        for link in [&c.link, &c.relative_to] {
            if t.body(link).is_none() {
                return Err(ModelError::BadElement {
                    path: file.clone(),
                    line: None,
                    element: format!("constraint on {}", c.link),
                    problem: format!("link '{link}' does not exist in {}", urdf.display()),
                });
            }
        }
    }
    Ok(())
}
