//! The rig's plates: one under each wheel station (an axle's left wheels, its right
//! wheels; twin tyres share one), two per axle, named after the axle in the description
//! (`AXLE_left`, `AXLE_right`: a two-axle truck's axles are `front` and `rear`, so its
//! plates are `front_left`, `front_right`, `rear_left`, `rear_right` as they always were).
//! A plate is its place in the rig's order, axle by axle from the front, left before
//! right; its names come from the truck's [`Plates`].

/// Most axles a truck may have.
pub const MAX_AXLES: usize = 4;
/// Most plates a rig may have (two per axle).
pub const MAX_PLATES: usize = 2 * MAX_AXLES;

/// A value per plate, in the rig's order; the entries past the truck's plates are unused.
/// Fixed in size so that the values of a physics step stay on the stack.
pub type PerPlate<T> = [T; MAX_PLATES];

/// A wheel station's side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The left (y > 0).
    Left,
    /// The right.
    Right,
}

impl Side {
    /// As a plate's name ends: `left`, `right`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// A shaker plate: its place in the rig's order (axle by axle from the front, left before
/// right).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Plate(u8);

impl Plate {
    /// The front axle's left plate.
    pub const FRONT_LEFT: Plate = Plate(0);
    /// The front axle's right plate.
    pub const FRONT_RIGHT: Plate = Plate(1);
    /// A two-axle truck's rear left plate.
    pub const REAR_LEFT: Plate = Plate(2);
    /// A two-axle truck's rear right plate.
    pub const REAR_RIGHT: Plate = Plate(3);

    /// The plate of an axle (from the front) and a side.
    pub fn of(axle: usize, side: Side) -> Plate {
        Plate((2 * axle + usize::from(side == Side::Right)) as u8)
    }

    /// The plate at a place in the rig's order.
    pub fn at(index: usize) -> Plate {
        Plate(index as u8)
    }

    /// Its place in the rig's order (its channel).
    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// The axle it is under, from the front.
    pub fn axle(self) -> usize {
        self.index() / 2
    }

    /// Its side.
    pub fn side(self) -> Side {
        if self.index().is_multiple_of(2) {
            Side::Left
        } else {
            Side::Right
        }
    }

    /// Whether it is under the front axle.
    pub fn is_front(self) -> bool {
        self.axle() == 0
    }

    /// Whether it is on the left track.
    pub fn is_left(self) -> bool {
        self.side() == Side::Left
    }
}

/// The plates of a truck on the rig: its axles' names, front first (two to four).
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Plates {
    axles: Vec<String>,
}

impl Default for Plates {
    /// A two-axle truck's: `front` and `rear`.
    fn default() -> Self {
        Plates::of_axles(vec!["front".into(), "rear".into()])
    }
}

impl Plates {
    /// The plates of axles of these names, front first.
    pub fn of_axles(axles: Vec<String>) -> Self {
        Plates { axles }
    }

    /// The axles' names, front first.
    pub fn axles(&self) -> &[String] {
        &self.axles
    }

    /// How many plates.
    pub fn len(&self) -> usize {
        2 * self.axles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.axles.is_empty()
    }

    /// Every plate, in the rig's order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Plate> + use<> {
        (0..self.len()).map(Plate::at)
    }

    /// A plate's name: `AXLE_left`, `AXLE_right`.
    pub fn name(&self, p: Plate) -> String {
        format!("{}_{}", self.axles[p.axle()], p.side().as_str())
    }

    /// Every plate's name, in the rig's order.
    pub fn names(&self) -> Vec<String> {
        self.iter().map(|p| self.name(p)).collect()
    }

    /// The plate of a name.
    pub fn by_name(&self, name: &str) -> Option<Plate> {
        self.iter().find(|p| self.name(*p) == name)
    }

    /// A plate's URDF link: `plate_AXLE_left`, `plate_AXLE_right`.
    pub fn link(&self, p: Plate) -> String {
        format!("plate_{}", self.name(p))
    }

    /// The plate of a URDF link.
    pub fn by_link(&self, link: &str) -> Option<Plate> {
        self.iter().find(|p| self.link(*p) == link)
    }

    /// The plates of names, or the first name that is not one, with the plates there are
    /// (for a message).
    pub fn parse(&self, names: &[String]) -> Result<Vec<Plate>, String> {
        names
            .iter()
            .map(|n| {
                self.by_name(n.trim()).ok_or_else(|| {
                    format!(
                        "'{n}' is not a plate of this truck (its plates: {})",
                        self.names().join(", ")
                    )
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_two_axle_trucks_plates_keep_their_names_and_order() {
        let p = Plates::default();
        assert_eq!(
            p.names(),
            ["front_left", "front_right", "rear_left", "rear_right"]
        );
        assert_eq!(p.link(Plate::REAR_RIGHT), "plate_rear_right");
        assert_eq!(Plate::of(1, Side::Left), Plate::REAR_LEFT);
        assert!(Plate::FRONT_RIGHT.is_front() && !Plate::FRONT_RIGHT.is_left());
    }

    #[test]
    fn a_three_axle_trucks_plates_are_named_after_its_axles() {
        let p = Plates::of_axles(vec!["front".into(), "drive_1".into(), "drive_2".into()]);
        assert_eq!(p.len(), 6);
        assert_eq!(p.name(Plate::at(5)), "drive_2_right");
        assert_eq!(p.by_name("drive_1_left"), Some(Plate::of(1, Side::Left)));
        let e = p.parse(&["rear_left".into()]).unwrap_err();
        assert!(
            e.contains("its plates: front_left, front_right, drive_1_left"),
            "{e}"
        );
    }
}
