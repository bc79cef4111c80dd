//! A design parameter: any element, group or link field that `--set` accepts, over a
//! range. One parameter may set several fields alike (`cabin_mount_front.k,cabin_mount_rear.k`,
//! the front and rear mounts as one design variable, as the thesis' scenarios do).

use serde::{Deserialize, Serialize};

use crate::study::{StudyError, finite_number};
use crate::vehicle::{Override, Truck};

/// One design variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// As written before `=`: `NAME.FIELD`, or several joined by commas.
    pub name: String,
    /// The `NAME.FIELD` keys it sets, all to the same value.
    pub keys: Vec<String>,
    /// Lowest value (the field's unit: N/m, N s/m, kg, m).
    pub from: f64,
    /// Highest value.
    pub to: f64,
    /// Grid points (full-factorial designs); `None` when only the range was given.
    pub points: Option<usize>,
}

impl Parameter {
    /// Parses `NAME.FIELD=FROM:TO[:N]` (`what`: the option, for messages).
    pub fn parse(text: &str, what: &str) -> Result<Self, StudyError> {
        let bad = |why: String| StudyError::Argument(format!("{what} '{text}': {why}"));
        let (name, range) = text.split_once('=').ok_or_else(|| {
            bad("expected NAME.FIELD=FROM:TO[:N], e.g. seat.k=30000:90000:7".into())
        })?;
        let keys: Vec<String> = name.split(',').map(|k| k.trim().to_string()).collect();
        for k in &keys {
            let ok = k
                .rsplit_once('.')
                .is_some_and(|(t, f)| !t.is_empty() && !f.is_empty());
            if !ok {
                return Err(bad(format!(
                    "'{k}' is not NAME.FIELD (an element, group or link and one of its fields)"
                )));
            }
        }
        let parts: Vec<&str> = range.split(':').collect();
        let num = |s: &str| -> Result<f64, StudyError> {
            finite_number(s).ok_or_else(|| bad(format!("'{s}' is not a finite number")))
        };
        let (from, to, points) = match parts.as_slice() {
            [a, b] => (num(a)?, num(b)?, None),
            [a, b, n] => {
                let n: usize = n
                    .trim()
                    .parse()
                    .map_err(|_| bad(format!("'{n}' is not a whole number of points")))?;
                if n == 0 {
                    return Err(bad("the range is empty (N = 0)".into()));
                }
                // Checked before a grid of N values is made.
                if n > super::sampling::MAX_DESIGNS {
                    return Err(bad(format!(
                        "{n} points are more than the {} designs a study may have",
                        super::sampling::MAX_DESIGNS
                    )));
                }
                (num(a)?, num(b)?, Some(n))
            }
            _ => return Err(bad("expected FROM:TO or FROM:TO:N after '='".into())),
        };
        if to < from {
            return Err(bad(format!("the range is inverted ({to} < {from})")));
        }
        if to == from && points.is_none_or(|n| n > 1) {
            return Err(bad(
                "an empty range cannot be searched or hold more than one point".into(),
            ));
        }
        Ok(Parameter {
            name: name.trim().to_string(),
            keys,
            from,
            to,
            points,
        })
    }

    /// The value at `u` in [0, 1] of the range.
    pub fn at(&self, u: f64) -> f64 {
        self.from + (self.to - self.from) * u
    }

    /// Where `value` sits in the range, 0 to 1.
    pub fn fraction(&self, value: f64) -> f64 {
        if self.to == self.from {
            0.0
        } else {
            (value - self.from) / (self.to - self.from)
        }
    }

    /// The overrides that set this parameter to `value`.
    pub fn overrides(&self, value: f64) -> Result<Vec<Override>, StudyError> {
        self.keys
            .iter()
            .map(|k| Override::from_key(k, value, "--param").map_err(StudyError::from))
            .collect()
    }
}

/// Refuses, before any work, a parameter the truck does not have or a range end the
/// field cannot take: both ends are applied to a copy of the truck.
pub fn check(parameters: &[Parameter], truck: &Truck) -> Result<(), StudyError> {
    if parameters.is_empty() {
        return Err(StudyError::Argument(
            "no parameter: give at least one --param NAME.FIELD=FROM:TO[:N]".into(),
        ));
    }
    for (i, p) in parameters.iter().enumerate() {
        if let Some((_, k)) = p
            .keys
            .iter()
            .enumerate()
            .find(|(j, k)| p.keys[..*j].contains(k))
        {
            return Err(StudyError::Argument(format!(
                "--param '{}': '{k}' is named twice",
                p.name
            )));
        }
        // A group and one of its members (or a link and an element) that set one field:
        // the later would silently win.
        for k in &p.keys {
            for q in &parameters[..=i] {
                for other in &q.keys {
                    if k == other {
                        continue;
                    }
                    if overlap(truck, k, other) {
                        return Err(StudyError::Argument(format!(
                            "--param '{}' and '{}' both set the field of '{}' ('{k}' and '{other}')",
                            q.name,
                            p.name,
                            shared_member(truck, k, other).unwrap_or_default()
                        )));
                    }
                }
            }
        }
        if let Some(q) = parameters[..i]
            .iter()
            .find(|q| q.keys.iter().any(|k| p.keys.contains(k)))
        {
            return Err(StudyError::Argument(format!(
                "--param '{}' and '{}' set the same field",
                q.name, p.name
            )));
        }
        for value in [p.from, p.to] {
            let mut t = truck.clone();
            for o in p.overrides(value)? {
                o.apply(&mut t)?;
            }
        }
    }
    Ok(())
}

/// The elements `NAME.FIELD` reaches on `truck`: a group's members, or an element itself.
fn members<'a>(truck: &'a Truck, key: &'a str) -> (Vec<&'a str>, &'a str) {
    let (name, field) = key.rsplit_once('.').unwrap_or((key, ""));
    let mut m: Vec<&str> = truck.group(name).map(|e| e.name.as_str()).collect();
    if m.is_empty() {
        m.push(name);
    }
    (m, field)
}

/// An element that both keys set the same field of.
fn shared_member(truck: &Truck, a: &str, b: &str) -> Option<String> {
    let (ma, fa) = members(truck, a);
    let (mb, fb) = members(truck, b);
    if fa != fb {
        return None;
    }
    ma.into_iter().find(|x| mb.contains(x)).map(String::from)
}

fn overlap(truck: &Truck, a: &str, b: &str) -> bool {
    shared_member(truck, a, b).is_some()
}

/// The overrides of one design (`values[i]` for `parameters[i]`).
pub fn design_overrides(
    parameters: &[Parameter],
    values: &[f64],
) -> Result<Vec<Override>, StudyError> {
    let mut out = Vec::new();
    for (p, v) in parameters.iter().zip(values) {
        out.extend(p.overrides(*v)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_reads_its_keys_range_and_points() {
        let p = Parameter::parse(
            "cabin_mount_front.k,cabin_mount_rear.k=2e4:2e5:19",
            "--param",
        )
        .unwrap();
        assert_eq!(p.keys, ["cabin_mount_front.k", "cabin_mount_rear.k"]);
        assert_eq!((p.from, p.to, p.points), (2e4, 2e5, Some(19)));
        let q = Parameter::parse("seat.c=500:3000", "--param").unwrap();
        assert_eq!(q.points, None);
        assert!((q.at(0.5) - 1750.0).abs() < 1e-12);
        for bad in [
            "seat.c",
            "seat=1:2",
            "seat.c=2:1",
            "seat.c=1:1",
            "seat.c=1:2:0",
            "seat.c=1:x",
            "seat.c=1:2:3:4",
            ".c=1:2",
        ] {
            assert!(Parameter::parse(bad, "--param").is_err(), "{bad}");
        }
    }
}
