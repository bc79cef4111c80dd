//! Names of the 3D truck's modes for a person: the body (or mirrored pair of bodies) that
//! holds the largest share of the mode's kinetic energy, and its motion that holds most of
//! that body's share ("cabin pitch", "front axle tramp", "seats heave in phase",
//! "seat frames bounce in antiphase", "tandem axles hop in antiphase", "frame torsion").
//!
//! A mirrored pair (two bodies of one mass whose centres of gravity mirror each other
//! across the vehicle's x-z plane, as the two seats and the two seat frames) shares a
//! symmetric or antisymmetric mode's energy equally: it is named as the pair, whichever of
//! the two holds a hair more, so that two such modes are told apart by their phase, not
//! named after one side twice.

use nalgebra::Complex;

use crate::multibody::{LinearisedMode, LinearisedModes, ModeBody};
use crate::vehicle::BodyRole;

type C64 = Complex<f64>;

/// The six motions of a body in a mode shape, vehicle axes.
pub const MOTIONS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// What holds a mode: one body, or a mirrored pair (indices into the modes' bodies).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Holder {
    /// One body.
    Body(usize),
    /// A mirrored pair.
    Pair(usize, usize),
}

impl Holder {
    /// The bodies it is.
    pub fn bodies(self) -> Vec<usize> {
        match self {
            Holder::Body(b) => vec![b],
            Holder::Pair(a, b) => vec![a, b],
        }
    }
}

/// The mirrored pairs among `bodies`: equal masses, centres of gravity mirrored in y (to
/// 1 mm), off the centre plane.
pub fn mirrored_pairs(bodies: &[ModeBody]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for a in 0..bodies.len() {
        for b in a + 1..bodies.len() {
            let (p, q) = (&bodies[a], &bodies[b]);
            let mirrored = (p.cg_m[0] - q.cg_m[0]).abs() < 1e-3
                && (p.cg_m[2] - q.cg_m[2]).abs() < 1e-3
                && (p.cg_m[1] + q.cg_m[1]).abs() < 1e-3
                && p.cg_m[1].abs() > 1e-3
                && (p.mass_kg - q.mass_kg).abs() <= 1e-9 * p.mass_kg.max(q.mass_kg);
            if mirrored {
                out.push((a, b));
            }
        }
    }
    out
}

/// The tandems among `bodies`: two axles one behind the other (consecutive from the front)
/// within [`TANDEM_SPREAD_M`] of each other, as a bogie's.
pub fn tandem_pairs(bodies: &[ModeBody]) -> Vec<(usize, usize)> {
    let axle = |i: usize| bodies.iter().position(|b| b.role == BodyRole::Axle(i));
    let mut out = Vec::new();
    for i in 0.. {
        let (Some(a), Some(b)) = (axle(i), axle(i + 1)) else {
            break;
        };
        if (bodies[a].cg_m[0] - bodies[b].cg_m[0]).abs() < TANDEM_SPREAD_M {
            out.push((a, b));
        }
    }
    out
}

/// Axles closer than this are a tandem (a bogie's axles are 1.2-1.5 m apart; a 4x2's or a
/// steer axle's are more than 2.5 m from the next), m.
pub const TANDEM_SPREAD_M: f64 = 2.0;

/// Each of a tandem's axles holds at least this share of the pair's energy in a mode
/// named after the tandem (below it the mode is the one axle's).
const TANDEM_SHARE: f64 = 0.2;

/// The holder of a mode: the body, mirrored pair or tandem with the largest share of its
/// kinetic energy (a tandem only when both its axles take part).
pub fn holder(
    mode: &LinearisedMode,
    pairs: &[(usize, usize)],
    tandems: &[(usize, usize)],
) -> Holder {
    let energy = |b: usize| mode.energy_j[b].iter().sum::<f64>();
    let mut best = (Holder::Body(0), f64::NEG_INFINITY);
    for b in 0..mode.energy_j.len() {
        if pairs.iter().any(|&(p, q)| p == b || q == b) {
            continue;
        }
        if energy(b) > best.1 {
            best = (Holder::Body(b), energy(b));
        }
    }
    for &(p, q) in pairs {
        let e = energy(p) + energy(q);
        if e > best.1 {
            best = (Holder::Pair(p, q), e);
        }
    }
    for &(p, q) in tandems {
        let e = energy(p) + energy(q);
        if e > best.1 && energy(p).min(energy(q)) >= TANDEM_SHARE * e {
            best = (Holder::Pair(p, q), e);
        }
    }
    best.0
}

/// The motion (index into [`MOTIONS`]) that holds most of the holder's energy.
pub fn dominant_motion(mode: &LinearisedMode, holder: Holder) -> usize {
    (0..6)
        .max_by(|&i, &j| {
            let e = |i: usize| {
                holder
                    .bodies()
                    .iter()
                    .map(|&b| mode.energy_j[b][i])
                    .sum::<f64>()
            };
            e(i).total_cmp(&e(j))
        })
        .unwrap_or(2)
}

fn label(body: &ModeBody) -> String {
    match body.role {
        BodyRole::Chassis => "chassis".into(),
        BodyRole::Cabin => "cabin".into(),
        BodyRole::DriverSeat => "driver seat".into(),
        BodyRole::CodriverSeat => "co-driver seat".into(),
        _ => body.name.replace('_', " "),
    }
}

/// What a pair is called: `seats` for the two seats, `tandem axles` for a tandem, else the
/// words their names share (`driver_seat_frame`, `codriver_seat_frame`: `seat frames`).
fn pair_label(a: &ModeBody, b: &ModeBody) -> String {
    if matches!((a.role, b.role), (BodyRole::Axle(_), BodyRole::Axle(_))) {
        return "tandem axles".into();
    }
    if matches!(
        (a.role, b.role),
        (BodyRole::DriverSeat, BodyRole::CodriverSeat)
            | (BodyRole::CodriverSeat, BodyRole::DriverSeat)
    ) {
        return "seats".into();
    }
    let (wa, wb): (Vec<&str>, Vec<&str>) =
        (a.name.split('_').collect(), b.name.split('_').collect());
    let suffix: Vec<&str> = wa
        .iter()
        .rev()
        .zip(wb.iter().rev())
        .take_while(|(x, y)| x == y)
        .map(|(x, _)| *x)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let prefix: Vec<&str> = wa
        .iter()
        .zip(&wb)
        .take_while(|(x, y)| x == y)
        .map(|(x, _)| *x)
        .collect();
    let common = if suffix.len() >= prefix.len() {
        suffix
    } else {
        prefix
    };
    if common.is_empty() {
        format!("{} and {}", label(a), label(b))
    } else {
        format!("{}s", common.join(" "))
    }
}

fn word(role: BodyRole, motion: usize) -> &'static str {
    let axle = matches!(role, BodyRole::Axle(_));
    let seat = matches!(role, BodyRole::DriverSeat | BodyRole::CodriverSeat);
    match (motion, axle, seat) {
        (0, _, _) => "fore-aft",
        (1, _, _) => "lateral",
        (2, true, _) => "hop",
        (2, _, true) => "heave",
        (2, _, _) => "bounce",
        (3, true, _) => "tramp",
        (3, _, _) => "roll",
        (4, true, _) => "wind-up",
        (4, _, _) => "pitch",
        _ => "yaw",
    }
}

/// Whether the pair's bodies move the same way in `motion` (their amplitudes' sum
/// larger than their difference).
fn in_phase(mode: &LinearisedMode, (a, b): (usize, usize), motion: usize) -> bool {
    let (x, y): (C64, C64) = (
        mode.body_shape[6 * a + motion],
        mode.body_shape[6 * b + motion],
    );
    (x + y).norm() >= (x - y).norm()
}

/// The name of mode `i` of `modes`.
pub fn name(modes: &LinearisedModes, i: usize) -> String {
    let mode = &modes.modes[i];
    let bodies = &modes.bodies;
    let pairs = mirrored_pairs(bodies);
    let h = holder(mode, &pairs, &tandem_pairs(bodies));
    // The frame's torsion: the holder is a body that a frame-torsion element joins to
    // another, and the two roll mostly against each other.
    let twists = modes.torsion_pairs.iter().any(|&(p, c)| {
        h.bodies().iter().any(|&b| b == p || b == c) && {
            let (rp, rc) = (mode.body_shape[6 * p + 3], mode.body_shape[6 * c + 3]);
            (rc - rp).norm() > (rc + rp).norm()
        }
    });
    if twists {
        return "frame torsion".into();
    }
    let motion = dominant_motion(mode, h);
    match h {
        Holder::Body(b) => format!("{} {}", label(&bodies[b]), word(bodies[b].role, motion)),
        Holder::Pair(a, b) => format!(
            "{} {} {}",
            pair_label(&bodies[a], &bodies[b]),
            word(bodies[a].role, motion),
            if in_phase(mode, (a, b), motion) {
                "in phase"
            } else {
                "in antiphase"
            }
        ),
    }
}

/// Every mode's name, in order.
pub fn names(modes: &LinearisedModes) -> Vec<String> {
    (0..modes.modes.len()).map(|i| name(modes, i)).collect()
}
