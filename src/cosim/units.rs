//! Units as FMI declares them (`<UnitDefinitions>`): each with its exponents of the SI
//! base units, so that a master converts or checks them. A channel's unit comes from the
//! suffix of its name (`_m_s2`, `_n`, ...), a parameter's from its law's declaration.

/// A unit: its name in the model description and its exponents of kg, m, s, rad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// The name (`m/s2`, `N.s/m`).
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        rad,
    }
}

/// Every unit a truck's variables use.
pub const UNITS: [Unit; 19] = [
    unit("m", 0, 1, 0, 0),
    unit("m/s", 0, 1, -1, 0),
    unit("m/s2", 0, 1, -2, 0),
    unit("rad", 0, 0, 0, 1),
    unit("rad/s", 0, 0, -1, 1),
    unit("rad/s2", 0, 0, -2, 1),
    unit("N", 1, 1, -2, 0),
    unit("N.m", 1, 2, -2, 0),
    unit("J", 1, 2, -2, 0),
    unit("N/m", 1, 0, -2, 0),
    unit("N.s/m", 1, 0, -1, 0),
    unit("N.m/rad", 1, 2, -2, -1),
    unit("N.m.s/rad", 1, 2, -1, -1),
    unit("Pa", 1, -1, -2, 0),
    unit("m2", 0, 2, 0, 0),
    unit("m3", 0, 3, 0, 0),
    unit("kg", 1, 0, 0, 0),
    unit("kg.m2", 1, 2, 0, 0),
    unit("s", 0, 0, 1, 0),
];

fn named(name: &str) -> Option<Unit> {
    UNITS.iter().copied().find(|u| u.name == name)
}

/// The unit of a channel, from its name's suffix (the tool's naming: `_m`, `_m_s`,
/// `_m_s2`, `_rad`, `_rad_s`, `_rad_s2`, `_n`, `_n_m`, `_j`); `None` for a count or a flag.
pub fn of_channel(name: &str) -> Option<Unit> {
    const SUFFIXES: [(&str, &str); 9] = [
        ("_rad_s2", "rad/s2"),
        ("_rad_s", "rad/s"),
        ("_m_s2", "m/s2"),
        ("_m_s", "m/s"),
        ("_n_m", "N.m"),
        ("_rad", "rad"),
        ("_m", "m"),
        ("_n", "N"),
        ("_j", "J"),
    ];
    SUFFIXES
        .iter()
        .find(|(suffix, _)| name.ends_with(suffix))
        .and_then(|(_, u)| named(u))
}

/// The unit of a law's parameter as its declaration writes it (`N s/m`, `m^2`), or
/// `None` for a dimensionless one.
pub fn of_parameter(unit: &str) -> Option<Unit> {
    let fmi = match unit {
        "N m s/rad" => "N.m.s/rad",
        "N m/rad" => "N.m/rad",
        "N s/m" => "N.s/m",
        "m^2" => "m2",
        "m^3" => "m3",
        "kg m^2" => "kg.m2",
        other => other,
    };
    named(fmi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_channel_unit_is_read_from_the_longest_suffix() {
        assert_eq!(of_channel("seat.acceleration_m_s2").unwrap().name, "m/s2");
        assert_eq!(of_channel("cabin_roll.rate_rad_s").unwrap().name, "rad/s");
        assert_eq!(
            of_channel("element.anti_roll.torque_n_m").unwrap().name,
            "N.m"
        );
        assert_eq!(of_channel("tyre.tyre_front_left.load_n").unwrap().name, "N");
        assert_eq!(of_channel("tyre.tyre_front_left.contact"), None);
        // N m/rad is kg m^2 s^-2 rad^-1.
        let u = of_parameter("N m/rad").unwrap();
        assert_eq!((u.kg, u.m, u.s, u.rad), (1, 2, -2, -1));
        assert_eq!(of_parameter(""), None);
    }
}
