//! The wheel stations: each axle has a left and a right one (twin tyres share one), and
//! the rig one plate under each. Checked of a whole truck: every tyre stands on a plate of
//! its own axle, every plate carries a tyre, left plates are on the left, and the axles
//! are listed front first, none at another's place.

use super::body::BodyRole;
use super::element::ElementRole;
use super::error::ModelError;
use super::{Side, Truck};

/// Two axles closer than this along the truck stand at one place, m (the smallest tandem
/// spread of heavy trucks is about 1.2 m; a tyre is about 1 m across).
pub const MIN_AXLE_SPACING_M: f64 = 0.1;

/// Every tyre on a plate of its axle, every plate under a tyre, each plate on its side,
/// the axles front first and apart.
pub(crate) fn check(t: &Truck) -> Result<(), ModelError> {
    tyres_on_their_axles(t)?;
    plates_carry_tyres(t)?;
    plates_on_their_sides(t)?;
    axles_in_order(t)
}

/// A tyre's plate is under its own axle: `plate_AXLE_left` carries a tyre of `AXLE_axle`.
fn tyres_on_their_axles(t: &Truck) -> Result<(), ModelError> {
    for e in t.elements.iter().filter(|e| e.role == ElementRole::Tyre) {
        let role = |l: &str| t.body(l).map(|b| b.role);
        if let (Some(BodyRole::Plate(p)), Some(BodyRole::Axle(a))) =
            (role(&e.parent), role(&e.child))
            && p.axle() != a
        {
            return Err(ModelError::BadElement {
                path: t.truck_file.clone(),
                line: e.line,
                element: e.name.clone(),
                problem: format!(
                    "the tyre stands on {} but carries {}: a plate is under its own axle's wheel station ({}'s plates are {} and {})",
                    e.parent,
                    e.child,
                    e.child,
                    t.plates.link(super::Plate::of(a, Side::Left)),
                    t.plates.link(super::Plate::of(a, Side::Right)),
                ),
            });
        }
    }
    Ok(())
}

/// Every plate carries a tyre: an axle has two wheel stations, a plate is under one.
fn plates_carry_tyres(t: &Truck) -> Result<(), ModelError> {
    for p in t.plates.iter() {
        let link = t.plates.link(p);
        let carried = t
            .elements
            .iter()
            .any(|e| e.role == ElementRole::Tyre && e.parent == link);
        if !carried {
            let axle = &t.plates.axles()[p.axle()];
            return Err(ModelError::BadLink {
                path: t.urdf_file.clone(),
                line: t.body(&link).and_then(|b| b.urdf_line),
                link,
                problem: format!(
                    "no tyre stands on it: the {axle} axle has one wheel station, not two (each axle needs a tyre element from each of its plates, {} and {}, to {})",
                    t.plates.link(super::Plate::of(p.axle(), Side::Left)),
                    t.plates.link(super::Plate::of(p.axle(), Side::Right)),
                    super::links::axle(axle),
                ),
            });
        }
    }
    Ok(())
}

/// A left plate stands at y > 0, a right one at y < 0 (x forward, y left, z up).
fn plates_on_their_sides(t: &Truck) -> Result<(), ModelError> {
    for p in t.plates.iter() {
        let link = t.plates.link(p);
        let Some(b) = t.body(&link) else { continue };
        let y = b.vehicle_from_link.translation.y;
        let wrong = match p.side() {
            Side::Left => y <= 0.0,
            Side::Right => y >= 0.0,
        };
        if wrong {
            return Err(ModelError::BadLink {
                path: t.urdf_file.clone(),
                line: b.urdf_line,
                link,
                problem: format!(
                    "it stands at y = {y} m, on the {} side: a {} plate stands at y {} 0 (the vehicle frame's y is to the left)",
                    if y > 0.0 { "left" } else { "right or middle" },
                    p.side().as_str(),
                    if p.side() == Side::Left { ">" } else { "<" },
                ),
            });
        }
    }
    Ok(())
}

/// The axles are listed front first (each behind the one before), none within
/// [`MIN_AXLE_SPACING_M`] of another.
fn axles_in_order(t: &Truck) -> Result<(), ModelError> {
    let axles = t.plates.axles();
    for i in 1..axles.len() {
        let ahead = t.body_with_role(BodyRole::Axle(i - 1));
        let this = t.body_with_role(BodyRole::Axle(i));
        let gap = ahead.cg_m.x - this.cg_m.x;
        if gap < MIN_AXLE_SPACING_M {
            return Err(ModelError::BadLink {
                path: t.urdf_file.clone(),
                line: this.urdf_line,
                link: this.name.clone(),
                problem: if gap.abs() < MIN_AXLE_SPACING_M {
                    format!(
                        "it stands at x = {} m, where {} stands ({} m apart): two axles at one place",
                        this.cg_m.x,
                        ahead.name,
                        crate::format::significant(gap.abs(), 3)
                    )
                } else {
                    format!(
                        "it stands at x = {} m, ahead of {} (x = {} m), which the truck file's `axles` lists before it: list the axles front first",
                        this.cg_m.x, ahead.name, ahead.cg_m.x
                    )
                },
            });
        }
    }
    Ok(())
}
