//! The half truck derived from a truck (Chapter 2's 7-DOF model, Table 4.2's names, for
//! any number of axles): each of its bodies with those lumped into it, each element
//! group's deflection per unit of the coordinates `q = [x1 .. xN, x(N+1), th(N+1), x(N+2),
//! th(N+2), x(N+3)]` (for two axles the thesis' `[x1, x2, x3, th3, x4, th4, x5]`) from its
//! attachment points, its rates as its laws' tangents, and the static equilibrium under
//! gravity (iterated with the rates of laws whose rate depends on their load).

use nalgebra::DMatrix;

use super::{
    DofMatrix, DofVector, HalfAxle, HalfElement, HalfTruck, HalfTruckDof, HalfTruckParameters,
    LinearError, STATIC_PASSES, THESIS_GROUPS,
};
use crate::vehicle::{Body, BodyRole, ElementRole, Truck};

/// One side of the symmetric truck.
const N_SIDES: f64 = 2.0;

/// Where a body's motion enters `q`: its bounce coordinate and its pitch coordinate
/// (with the body's CG x for the lever arm), or a road input.
enum Place {
    Body {
        bounce: usize,
        pitch: Option<usize>,
        cg_x_m: f64,
    },
    Road(usize),
}

/// A body's CG x with the bodies lumped into it, m.
fn cg_x(truck: &Truck, b: &Body) -> f64 {
    truck.lumped_mass_and_cg(&b.name).1.x
}

/// Refuses an element on a body the half truck has no coordinate for, that is not lumped
/// into one that has.
fn check_placed(truck: &Truck) -> Result<(), LinearError> {
    for e in &truck.elements {
        for link in [&e.parent, &e.child] {
            let host = truck.half_truck_body(link);
            if truck.body(host).is_some_and(|b| b.role == BodyRole::Other) {
                return Err(LinearError::Unplaced {
                    file: truck.truck_file.clone(),
                    link: link.clone(),
                    element: e.name.clone(),
                });
            }
        }
    }
    Ok(())
}

/// The truck's axles, front first: their bodies and names (the link's name without its
/// `_axle`).
fn axles(truck: &Truck) -> Vec<(&Body, String)> {
    truck
        .plates
        .axles()
        .iter()
        .enumerate()
        .map(|(i, name)| (truck.body_with_role(BodyRole::Axle(i)), name.clone()))
        .collect()
}

/// Where a link's motion enters `q` (after [`check_placed`]), for a truck of `n_axles`.
fn place(truck: &Truck, link: &str, n_axles: usize) -> Place {
    let b = truck.body(truck.half_truck_body(link)).expect("validated");
    let (bounce, pitch) = match b.role {
        BodyRole::Axle(i) => (HalfTruckDof::Axle(i), None),
        BodyRole::Chassis => (
            HalfTruckDof::ChassisBounce,
            Some(HalfTruckDof::ChassisPitch),
        ),
        BodyRole::Cabin => (HalfTruckDof::CabinBounce, Some(HalfTruckDof::CabinPitch)),
        BodyRole::DriverSeat | BodyRole::CodriverSeat => (HalfTruckDof::Seat, None),
        BodyRole::Plate(p) => return Place::Road(p.axle()),
        BodyRole::Ground | BodyRole::Other => {
            unreachable!("every element's bodies were placed before")
        }
    };
    Place::Body {
        bounce: bounce.index(n_axles),
        pitch: pitch.map(|p| p.index(n_axles)),
        cg_x_m: cg_x(truck, b),
    }
}

/// The vertical displacement of a point of `link` at `x_m` per unit of each coordinate
/// (of a truck of `n_axles`), or the road input it is on.
fn point_row(truck: &Truck, link: &str, x_m: f64, n_axles: usize) -> (DofVector, Option<usize>) {
    let mut row = DofVector::zeros(n_axles + super::BODY_DOF);
    match place(truck, link, n_axles) {
        Place::Body {
            bounce,
            pitch,
            cg_x_m,
        } => {
            row[bounce] = 1.0;
            if let Some(p) = pitch {
                row[p] = x_m - cg_x_m;
            }
            (row, None)
        }
        Place::Road(axle) => (row, Some(axle)),
    }
}

/// The element of group `g` (its members all alike, left and right), per side: its rates
/// the sum of its members' tangents.
fn group_element(
    truck: &Truck,
    g: &str,
    role: &str,
    n_axles: usize,
) -> Result<HalfElement, LinearError> {
    let members: Vec<_> = truck.group(g).collect();
    if members.is_empty() {
        return Err(LinearError::MissingGroup {
            file: truck.truck_file.clone(),
            group: g.to_string(),
            role: role.to_string(),
        });
    }
    let mut first: Option<(DofVector, Option<usize>, &str)> = None;
    for e in &members {
        let (up_link, low_link) = e.upper_lower_links();
        let (up, low) = e.upper_lower_points();
        let (ru, au) = point_row(truck, up_link, up.x, n_axles);
        let (rl, al) = point_row(truck, low_link, low.x, n_axles);
        let b = ru - rl;
        // A plate at the lower end enters as -y (d = b.q - y).
        let road = al.or(au);
        match &first {
            None => first = Some((b, road, &e.name)),
            Some((b0, road0, name0)) => {
                if (&b - b0).amax() > 1e-6 || road != *road0 {
                    return Err(LinearError::Asymmetric {
                        file: truck.truck_file.clone(),
                        group: g.to_string(),
                        a: name0.to_string(),
                        b: e.name.clone(),
                    });
                }
            }
        }
    }
    let (b, road, _) = first.expect("non-empty group");
    // Each element's k and c: its law's tangent at the design geometry.
    let (k, c) = members
        .iter()
        .map(|e| e.vertical_rates())
        .fold((0.0, 0.0), |(k, c), (ek, ec)| (k + ek, c + ec));
    Ok(HalfElement {
        name: g.to_string(),
        stiffness_n_m: k / N_SIDES,
        damping_n_s_m: c / N_SIDES,
        b,
        road,
        is_tyre: members.iter().all(|e| e.role == ElementRole::Tyre),
    })
}

/// The groups every half truck has, with what each is: each axle's tyres, then each
/// axle's suspension (`tyre_NAME`, `suspension_NAME`), then the cabin mounts and the seat;
/// for two axles the thesis' seven, in the order of k1..k7.
fn required_groups(axles: &[(&Body, String)]) -> Vec<(String, String)> {
    if axles.len() == 2 && axles[0].1 == "front" && axles[1].1 == "rear" {
        return THESIS_GROUPS
            .iter()
            .zip(crate::kinds::groups::THESIS_ROLES)
            .map(|(g, r)| (g.to_string(), r.to_string()))
            .collect();
    }
    let mut out: Vec<(String, String)> = axles
        .iter()
        .map(|(_, a)| (format!("tyre_{a}"), format!("the {a} axle's tyres")))
        .collect();
    out.extend(axles.iter().map(|(_, a)| {
        (
            format!("suspension_{a}"),
            format!("the {a} axle's suspension"),
        )
    }));
    for (g, r) in [
        (
            crate::kinds::groups::CABIN_MOUNT_FRONT,
            "the front cabin mounts",
        ),
        (
            crate::kinds::groups::CABIN_MOUNT_REAR,
            "the rear cabin mounts",
        ),
        (crate::kinds::groups::SEAT, "the seat"),
    ] {
        out.push((g.to_string(), r.to_string()));
    }
    out
}

/// The elements: the required groups (the thesis' seven for two axles), then the other
/// groups between two of its bodies. An element inside one lump (an engine mount, the
/// frame's torsion spring, a seat cushion) deflects only when the lump does not move as
/// one: the half truck has no such motion, so it has no such element.
fn elements(truck: &Truck, axles: &[(&Body, String)]) -> Result<Vec<HalfElement>, LinearError> {
    let mut groups = required_groups(axles);
    for g in truck.half_truck_groups() {
        if !groups.iter().any(|(h, _)| h == g) {
            groups.push((g.to_string(), "extra".to_string()));
        }
    }
    groups
        .iter()
        .map(|(g, role)| group_element(truck, g, role, axles.len()))
        .collect()
}

/// The masses and pitch inertias of `q`, per side: each body with the ones lumped into
/// it, its pitch inertia with that of the bodies whose pitch rides on it (the axles on
/// the frame, the seats in the cabin).
fn masses(truck: &Truck, axles: &[(&Body, String)]) -> Vec<f64> {
    let body = |role| truck.body_with_role(role);
    let mass = |b: &Body| truck.lumped_mass_and_cg(&b.name).0;
    let pitch_inertia = |b: &Body| truck.lumped_pitch_inertia_kg_m2(&b.name);
    let half = 1.0 / N_SIDES;
    let mut m: Vec<f64> = axles.iter().map(|(b, _)| mass(b) * half).collect();
    m.extend([
        mass(body(BodyRole::Chassis)) * half,
        pitch_inertia(body(BodyRole::Chassis)) * half,
        mass(body(BodyRole::Cabin)) * half,
        pitch_inertia(body(BodyRole::Cabin)) * half,
        (mass(body(BodyRole::DriverSeat)) + mass(body(BodyRole::CodriverSeat))) * half,
    ]);
    m
}

/// The matrices of the elements: `K = sum k b b^T`, `C = sum c b b^T`, and the road's
/// columns, one per axle (`d = b.q - y`: an element's force -(k d + c d') b contributes
/// +k b y).
type Matrices = (DofMatrix, DofMatrix, DMatrix<f64>, DMatrix<f64>);

fn assemble(elements: &[HalfElement], n: usize, n_axles: usize) -> Matrices {
    let mut stiffness = DofMatrix::zeros(n, n);
    let mut damping = DofMatrix::zeros(n, n);
    let mut road_stiffness = DMatrix::<f64>::zeros(n, n_axles);
    let mut road_damping = DMatrix::<f64>::zeros(n, n_axles);
    for e in elements {
        let bbt = &e.b * e.b.transpose();
        stiffness += &bbt * e.stiffness_n_m;
        damping += &bbt * e.damping_n_s_m;
        if let Some(col) = e.road {
            let mut ks = road_stiffness.column_mut(col);
            ks += &e.b * e.stiffness_n_m;
            let mut cs = road_damping.column_mut(col);
            cs += &e.b * e.damping_n_s_m;
        }
    }
    (stiffness, damping, road_stiffness, road_damping)
}

/// Static equilibrium under gravity: `K q_s = -m g` on the bounce coordinates; the
/// preload that holds the design geometry is each element's `-k d(q_s)`. A law whose rate
/// depends on its load (an air spring) is linearised at its static load: the equilibrium
/// and the rates are iterated together, each member of a group carrying an equal share of
/// the group's load (left and right); laws whose rate does not depend on the load settle
/// in one pass. Only laws that can carry a static load take part (a damper, a friction,
/// an end stop carry none, whatever their tangent). Returns the matrices at the rates of
/// the equilibrium and each element's static force.
fn static_equilibrium(
    truck: &Truck,
    elements: &mut [HalfElement],
    m: &[f64],
    axle_names: &[String],
) -> Result<(Matrices, Vec<f64>), LinearError> {
    let n = m.len();
    let n_axles = axle_names.len();
    let mut weight = DofVector::zeros(n);
    for d in HalfTruckDof::all(n_axles) {
        if !d.is_rotation() {
            weight[d.index(n_axles)] = -m[d.index(n_axles)] * truck.gravity_m_s2;
        }
    }
    let carries: Vec<bool> = elements
        .iter()
        .map(|e| truck.group(&e.name).any(|m| m.law.carries_load()))
        .collect();
    let mut change = f64::NAN;
    for _ in 0..STATIC_PASSES {
        let carrying: Vec<HalfElement> = elements
            .iter()
            .zip(&carries)
            .filter(|(_, c)| **c)
            .map(|(e, _)| e.clone())
            .collect();
        let (stiffness, ..) = assemble(&carrying, n, n_axles);
        let sag = stiffness
            .clone()
            .lu()
            .solve(&weight)
            .filter(|v| v.iter().all(|x| x.is_finite()))
            .ok_or_else(|| LinearError::NoEquilibrium {
                free: free_coordinate(&stiffness, &carrying, axle_names),
            })?;
        let static_force_n: Vec<f64> = elements
            .iter()
            .zip(&carries)
            .map(|(e, c)| {
                if *c {
                    -e.stiffness_n_m * e.b.dot(&sag)
                } else {
                    0.0
                }
            })
            .collect();
        change = retangent(truck, elements, &static_force_n);
        if change <= 1e-12 {
            return Ok((assemble(elements, n, n_axles), static_force_n));
        }
    }
    Err(LinearError::NoEquilibrium {
        free: format!(
            "the load-dependent rates did not settle in {STATIC_PASSES} passes (they changed by {change:.1e} in the last): is an air spring's or a leaf spring's load beyond its range?"
        ),
    })
}

/// Each element's rates at its static force (its members' tangents at their share of
/// it); returns the largest relative change.
fn retangent(truck: &Truck, elements: &mut [HalfElement], static_force_n: &[f64]) -> f64 {
    let mut change = 0.0f64;
    for (e, force) in elements.iter_mut().zip(static_force_n) {
        let members: Vec<_> = truck.group(&e.name).collect();
        let load = force * N_SIDES / members.len() as f64;
        let (k, c) = members
            .iter()
            .map(|m| m.law.vertical_tangent(load))
            .fold((0.0, 0.0), |(k, c), (mk, mc)| (k + mk, c + mc));
        let (k, c) = (k / N_SIDES, c / N_SIDES);
        change = change.max((k - e.stiffness_n_m).abs() / k.abs().max(1.0));
        change = change.max((c - e.damping_n_s_m).abs() / c.abs().max(1.0));
        e.stiffness_n_m = k;
        e.damping_n_s_m = c;
    }
    change
}

fn mean_x(truck: &Truck, group: &str) -> f64 {
    let xs: Vec<f64> = truck.group(group).map(|e| e.child_point_m.x).collect();
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// Table 4.2's parameters of the half truck, for a truck of the thesis' layout (its seven
/// groups: two axles named `front` and `rear`).
fn parameters(truck: &Truck, m: &[f64], elements: &[HalfElement]) -> Option<HalfTruckParameters> {
    let thesis = elements.len() >= THESIS_GROUPS.len()
        && THESIS_GROUPS
            .iter()
            .zip(elements)
            .all(|(g, e)| *g == e.name);
    if !thesis || m.len() != 7 {
        return None;
    }
    let body = |role| truck.body_with_role(role);
    let x = |role| cg_x(truck, body(role));
    let k = |i: usize| elements[i].stiffness_n_m;
    let c = |i: usize| elements[i].damping_n_s_m;
    Some(HalfTruckParameters {
        m1_kg: m[0],
        m2_kg: m[1],
        m3_kg: m[2],
        i3_kg_m2: m[3],
        m4_kg: m[4],
        i4_kg_m2: m[5],
        m5_kg: m[6],
        k_n_m: std::array::from_fn(k),
        c_n_s_m: std::array::from_fn(c),
        l1_m: x(BodyRole::Axle(0)) - x(BodyRole::Chassis),
        l3_m: x(BodyRole::Chassis) - x(BodyRole::Axle(truck.plates.axles().len() - 1)),
        l2_m: mean_x(truck, crate::kinds::groups::CABIN_MOUNT_FRONT) - x(BodyRole::Cabin),
        l4_m: x(BodyRole::Cabin) - mean_x(truck, crate::kinds::groups::CABIN_MOUNT_REAR),
    })
}

impl HalfTruck {
    /// Derives the half truck from a validated truck.
    pub fn from_truck(truck: &Truck) -> Result<Self, LinearError> {
        check_placed(truck)?;
        let axles = axles(truck);
        let mut elements = elements(truck, &axles)?;
        let m = masses(truck, &axles);
        let ((stiffness, damping, road_stiffness, road_damping), static_force_n) =
            static_equilibrium(
                truck,
                &mut elements,
                &m,
                &axles.iter().map(|a| a.1.clone()).collect::<Vec<_>>(),
            )?;
        let front_x = axles[0].0.cg_m.x;
        Ok(HalfTruck {
            axles: axles
                .iter()
                .map(|(b, name)| HalfAxle {
                    name: name.clone(),
                    link: b.name.clone(),
                    behind_front_m: front_x - b.cg_m.x,
                })
                .collect(),
            parameters: parameters(truck, &m, &elements),
            mass: DofMatrix::from_diagonal(&DofVector::from_vec(m)),
            elements,
            damping,
            stiffness,
            road_stiffness,
            road_damping,
            static_force_n,
            wheelbase_m: truck.wheelbase_m(),
        })
    }
}

/// What a singular stiffness leaves free in the half truck: the coordinate that holds most
/// of its null vector, and the element groups that act on it with their rates.
fn free_coordinate(stiffness: &DofMatrix, elements: &[HalfElement], axles: &[String]) -> String {
    let n = stiffness.nrows();
    let n_axles = axles.len();
    let eig = stiffness.clone().symmetric_eigen();
    let smallest = (0..n)
        .min_by(|a, b| {
            eig.eigenvalues[*a]
                .abs()
                .total_cmp(&eig.eigenvalues[*b].abs())
        })
        .unwrap_or(0);
    let v = eig.eigenvectors.column(smallest);
    let dof = (0..n)
        .max_by(|a, b| v[*a].abs().total_cmp(&v[*b].abs()))
        .unwrap_or(0);
    let d = HalfTruckDof::all(n_axles)[dof];
    let on: Vec<String> = elements
        .iter()
        .filter(|e| e.b[dof] != 0.0)
        .map(|e| format!("{} (k = {} N/m)", e.name, e.stiffness_n_m))
        .collect();
    format!(
        "its stiffness is singular: nothing holds {} ({}); the element groups on it are {}: is a rate zero?",
        d.symbol(n_axles),
        dof_name(d, axles),
        if on.is_empty() {
            "none".to_string()
        } else {
            on.join(", ")
        }
    )
}

/// A coordinate's name in messages (as [`HalfTruck::dof_name`]).
fn dof_name(d: HalfTruckDof, axles: &[String]) -> String {
    match d {
        HalfTruckDof::Axle(i) => format!("{}_axle", axles[i]),
        HalfTruckDof::ChassisBounce => "chassis".into(),
        HalfTruckDof::ChassisPitch => "chassis_pitch".into(),
        HalfTruckDof::CabinBounce => "cabin".into(),
        HalfTruckDof::CabinPitch => "cabin_pitch".into(),
        HalfTruckDof::Seat => "seat".into(),
    }
}
