//! The values a heavy truck's parts take, by role, checked before any model is built: a
//! value outside its part's typical range is a warning that names the element or link,
//! the value and the range; one a thousand times past the range (a rate or a damping
//! either way, the chassis', cabin's or an axle's mass below it; a tyre that carries
//! nothing) is refused, with the same words, before it shows up later as a singular
//! stiffness, a step limit of nanoseconds or a divergence.
//!
//! The ranges are wide on purpose (a check never fires on sane input): rates and damping
//! from the thesis' Tables 4.2 and 4.3 and the full truck's sources (`models/full-truck/`),
//! each range spanning light rigid trucks to heavy tractors; masses from a seat with its
//! occupant to a laden chassis.

use super::Truck;
use super::body::BodyRole;
use super::element::ElementRole;
use super::error::ModelError;

/// How far past its typical range a value is refused (a factor either way).
const REFUSED_BEYOND: f64 = 1e3;

/// A typical range of a value, in its unit.
#[derive(Debug, Clone, Copy)]
struct Range {
    low: f64,
    high: f64,
}

impl Range {
    const fn new(low: f64, high: f64) -> Self {
        Range { low, high }
    }

    fn text(&self, unit: &str) -> String {
        format!("{} to {} {unit}", number(self.low), number(self.high))
    }
}

/// A value as a message shows it: as written where it is of a usual size, else in
/// scientific notation (`1e300`, not three hundred digits).
fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The typical vertical rate `k` of an element of a role, N/m (per element: a twin
/// tyre's pair is one element).
fn rate_n_m(role: ElementRole) -> Option<Range> {
    Some(match role {
        // A radial truck tyre 0.7-1.2 MN/m; a twin pair up to twice that.
        ElementRole::Tyre => Range::new(2e5, 5e6),
        // Leaf and air suspensions per wheel station, light front to laden rear.
        ElementRole::LeafSpring => Range::new(2e4, 2e6),
        // Rubber and air cab mounts (Table 4.3 spans 20-400 kN/m).
        ElementRole::CabinMount => Range::new(5e3, 2e6),
        // Mechanical and air seat suspensions.
        ElementRole::SeatSuspension => Range::new(2e3, 2e5),
        ElementRole::SeatCushion => Range::new(1e4, 5e5),
        // Engine mounts: a stiff rubber block each.
        ElementRole::EngineMount => Range::new(5e4, 1e7),
        _ => return None,
    })
}

/// The typical vertical damping `c` of an element of a role, N s/m (none is implausible
/// at zero: a part may have no damper).
fn damping_n_s_m(role: ElementRole) -> Option<Range> {
    Some(match role {
        ElementRole::Tyre => Range::new(0.0, 2e4),
        ElementRole::LeafSpring => Range::new(0.0, 1e5),
        ElementRole::CabinMount => Range::new(0.0, 5e4),
        ElementRole::SeatSuspension => Range::new(0.0, 2e4),
        ElementRole::SeatCushion => Range::new(0.0, 2e4),
        ElementRole::EngineMount => Range::new(0.0, 5e4),
        _ => return None,
    })
}

/// The typical mass of a body of a role, kg.
fn mass_kg(role: BodyRole) -> Option<Range> {
    Some(match role {
        // The sprung frame with what it carries: a light rigid's to a laden tractor's.
        BodyRole::Chassis => Range::new(300.0, 4e4),
        BodyRole::Cabin => Range::new(200.0, 5000.0),
        BodyRole::Axle(_) => Range::new(100.0, 3000.0),
        // A seat with its occupant (or the occupant's share on the seat).
        BodyRole::DriverSeat | BodyRole::CodriverSeat => Range::new(20.0, 400.0),
        BodyRole::Plate(_) => Range::new(5.0, 5000.0),
        BodyRole::Other => Range::new(1.0, 4e4),
        BodyRole::Ground => return None,
    })
}

/// What is wrong with `value` against `range` (`None`: typical), and whether it is
/// beyond [`REFUSED_BEYOND`] of it.
fn judge(value: f64, range: Range) -> Option<bool> {
    let low_refused = range.low / REFUSED_BEYOND;
    let high_refused = range.high * REFUSED_BEYOND;
    if value < range.low {
        Some(range.low > 0.0 && value < low_refused)
    } else if value > range.high {
        Some(value > high_refused)
    } else {
        None
    }
}

/// Each value outside its typical range: its text, and whether it is refused.
fn findings(t: &Truck) -> Vec<(String, bool, Where)> {
    let mut out = Vec::new();
    for e in &t.elements {
        let role = e.role.as_str();
        if let (Some(k), Some(range)) = (e.law.get("k"), rate_n_m(e.role)) {
            if e.role == ElementRole::Tyre && k == 0.0 {
                out.push((
                    format!(
                        "k = 0: a tyre with no rate carries nothing (a tyre's k is typically {})",
                        range.text("N/m")
                    ),
                    true,
                    Where::Element(e.name.clone(), e.line),
                ));
            } else if k > 0.0
                && let Some(refused) = judge(k, range)
            {
                out.push((
                    format!(
                        "k = {} N/m is outside the typical range of its role ({role}: {}){}",
                        number(k),
                        range.text("N/m"),
                        verdict(refused)
                    ),
                    refused,
                    Where::Element(e.name.clone(), e.line),
                ));
            }
        }
        if let (Some(c), Some(range)) = (e.law.get("c"), damping_n_s_m(e.role))
            && let Some(refused) = judge(c, range)
        {
            out.push((
                format!(
                    "c = {} N s/m is outside the typical range of its role ({role}: {}){}",
                    number(c),
                    range.text("N s/m"),
                    verdict(refused)
                ),
                refused,
                Where::Element(e.name.clone(), e.line),
            ));
        }
    }
    for b in &t.bodies {
        let Some(range) = mass_kg(b.role) else {
            continue;
        };
        // A mass far above its range is only a warning: a body made immovable by a huge
        // mass is an analyst's way of holding it, as a seat made near-massless is of
        // leaving it out (the hand models of the tests do both). The truck's structure
        // (chassis, cabin, axles) a thousand times too light is refused.
        let structural = matches!(
            b.role,
            BodyRole::Chassis | BodyRole::Cabin | BodyRole::Axle(_)
        );
        if let Some(refused) =
            judge(b.mass_kg, range).map(|r| r && structural && b.mass_kg < range.low)
        {
            out.push((
                format!(
                    "mass = {} kg is outside the typical range of its role ({}: {}){}",
                    number(b.mass_kg),
                    role_name(b.role),
                    range.text("kg"),
                    verdict(refused)
                ),
                refused,
                Where::Link(b.name.clone(), b.urdf_line),
            ));
        }
    }
    out
}

/// Where a finding is.
enum Where {
    Element(String, Option<usize>),
    Link(String, Option<usize>),
}

fn verdict(refused: bool) -> &'static str {
    if refused {
        ": more than a thousand times past it, no truck's (a unit mistake?)"
    } else {
        ": is it right?"
    }
}

fn role_name(role: BodyRole) -> &'static str {
    match role {
        BodyRole::Chassis => "chassis",
        BodyRole::Cabin => "cabin",
        BodyRole::Axle(_) => "axle",
        BodyRole::DriverSeat | BodyRole::CodriverSeat => "seat with its occupant",
        BodyRole::Plate(_) => "rig's plate",
        BodyRole::Other | BodyRole::Ground => "truck's body",
    }
}

/// Refuses the first value past what any truck could have, naming the element or link,
/// the value and its part's typical range.
pub(crate) fn refusals(t: &Truck) -> Result<(), ModelError> {
    match findings(t).into_iter().find(|f| f.1) {
        None => Ok(()),
        Some((problem, _, Where::Element(element, line))) => Err(ModelError::BadElement {
            path: t.truck_file.clone(),
            line,
            element,
            problem,
        }),
        Some((problem, _, Where::Link(link, line))) => Err(ModelError::BadLink {
            path: t.urdf_file.clone(),
            line,
            link,
            problem,
        }),
    }
}

/// The values outside their typical ranges, as warnings.
pub(crate) fn warnings(t: &Truck) -> Vec<String> {
    findings(t)
        .into_iter()
        .filter(|f| !f.1)
        .map(|(problem, _, at)| match at {
            Where::Element(e, _) => {
                format!("{}: element '{e}': {problem}", t.truck_file.display())
            }
            Where::Link(l, _) => format!("{}: link '{l}': {problem}", t.urdf_file.display()),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_typical_implausible_or_refused_by_its_distance_from_the_range() {
        let r = Range::new(2e5, 5e6);
        assert_eq!(judge(9e5, r), None);
        assert_eq!(judge(1e5, r), Some(false));
        assert_eq!(judge(1e8, r), Some(false));
        assert_eq!(judge(1.0, r), Some(true));
        assert_eq!(judge(1e300, r), Some(true));
        // A range that starts at zero refuses nothing below it.
        assert_eq!(judge(0.0, Range::new(0.0, 2e4)), None);
    }
}
