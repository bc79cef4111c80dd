//! How the half truck lumps a truck: the bodies it moves as one (a truck file's
//! `[[lump]]`: the engine and the rear frame with the chassis, a seat's frame with its
//! pan), the element groups it has an element for, and the mass, centre of gravity and
//! pitch inertia of each of its bodies with what is lumped into it and what rides on it.

use nalgebra::Vector3;

use crate::vehicle::{Body, ForceElement, Truck};

impl Truck {
    /// The body a link moves with in the half truck: the one it is lumped into, or itself.
    pub fn half_truck_body<'a>(&'a self, link: &'a str) -> &'a str {
        self.lumps
            .iter()
            .find(|l| l.link == link)
            .map_or(link, |l| l.into.as_str())
    }

    /// The bodies the half truck moves as one with `link`: itself and those lumped into it.
    pub fn lumped_with<'a>(&'a self, link: &'a str) -> Vec<&'a Body> {
        self.bodies
            .iter()
            .filter(|b| {
                b.name == link
                    || self
                        .lumps
                        .iter()
                        .any(|l| l.link == b.name && l.into == link)
            })
            .collect()
    }

    /// Whether an element acts inside one lump (an engine mount, a cushion): the half
    /// truck has no motion that deflects it.
    pub fn inside_one_lump(&self, e: &ForceElement) -> bool {
        self.half_truck_body(&e.parent) == self.half_truck_body(&e.child)
    }

    /// The groups the half truck has an element for: those of vertical springs, dampers
    /// and stops that act between two of its bodies, in file order.
    pub fn half_truck_groups(&self) -> Vec<&str> {
        self.groups()
            .into_iter()
            .filter(|g| {
                self.group(g)
                    .all(|e| e.role.is_vertical_spring() && !self.inside_one_lump(e))
            })
            .collect()
    }

    /// Mass, kg, and centre of gravity, m, of `link` with the bodies lumped into it.
    pub fn lumped_mass_and_cg(&self, link: &str) -> (f64, nalgebra::Point3<f64>) {
        let members = self.lumped_with(link);
        let mass: f64 = members.iter().map(|b| b.mass_kg).sum();
        let moment = members
            .iter()
            .fold(Vector3::zeros(), |m, b| m + b.cg_m.coords * b.mass_kg);
        (mass, nalgebra::Point3::from(moment / mass.max(1e-300)))
    }

    /// The pitch inertia the half truck gives `link`, kg m^2: of itself and the bodies
    /// lumped into it about their common CG (parallel axes in the x-z plane), and of the
    /// bodies whose pitch rides on any of them (guided with pitch locked, at any depth:
    /// the axles on the frame, the seats and their frames in the cabin), about their own
    /// CGs (they move vertically apart from it).
    pub fn lumped_pitch_inertia_kg_m2(&self, link: &str) -> f64 {
        let members = self.lumped_with(link);
        let (_, cg) = self.lumped_mass_and_cg(link);
        let own: f64 = members
            .iter()
            .map(|b| {
                let r = b.cg_m - cg;
                b.inertia_kg_m2[(1, 1)] + b.mass_kg * (r.x * r.x + r.z * r.z)
            })
            .sum();
        let mut carried: Vec<&str> = members.iter().map(|b| b.name.as_str()).collect();
        let n_members = carried.len();
        loop {
            let next: Vec<&str> = self
                .bodies
                .iter()
                .filter(|b| !carried.contains(&b.name.as_str()))
                .filter(|b| {
                    self.guide(&b.name).is_some_and(|g| {
                        carried.contains(&g.parent.as_str())
                            && !g.free_rotations.iter().any(|a| a.y.abs() > 1e-9)
                    })
                })
                .map(|b| b.name.as_str())
                .collect();
            if next.is_empty() {
                break;
            }
            carried.extend(next);
        }
        own + carried[n_members..]
            .iter()
            .filter_map(|n| self.body(n))
            .map(|b| b.inertia_kg_m2[(1, 1)])
            .sum::<f64>()
    }
}
