//! How the designs of a study are chosen: a full-factorial grid, a Latin hypercube or an
//! Owen-scrambled Sobol sequence over the parameters' ranges. Every design set is a pure
//! function of its inputs (the seed included): shards of one study agree on it.

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::Parameter;
use crate::study::StudyError;

/// Most designs a study may have before any model is asked (memory of the design list).
pub const MAX_DESIGNS: usize = 10_000_000;

/// The design of experiments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Sampling {
    /// Every combination of the parameters' grid points, the first parameter outermost.
    Grid,
    /// Latin hypercube: `samples` designs, each parameter's range cut into `samples`
    /// strata with one design in each (McKay, Beckman and Conover 1979).
    Lhs {
        /// Number of designs.
        samples: usize,
        /// Seed of the strata's permutations and the positions in them.
        seed: u64,
    },
    /// The first `samples` points of a Sobol sequence, Owen-scrambled by `seed`
    /// (Burley 2020, "Practical hash-based Owen scrambling").
    Sobol {
        /// Number of designs.
        samples: usize,
        /// Scrambling seed.
        seed: u64,
    },
}

impl Sampling {
    /// The name of the design (`grid`, `lhs`, `sobol`).
    pub fn name(&self) -> &'static str {
        match self {
            Sampling::Grid => "grid",
            Sampling::Lhs { .. } => "lhs",
            Sampling::Sobol { .. } => "sobol",
        }
    }
}

/// Grid values of a parameter: `points` evenly from `from` to `to`.
pub fn grid_values(p: &Parameter) -> Result<Vec<f64>, StudyError> {
    let n = p.points.ok_or_else(|| {
        StudyError::Argument(format!(
            "--param '{}': a grid needs its number of points (FROM:TO:N), or use --design lhs|sobol --samples N",
            p.name
        ))
    })?;
    Ok(if n == 1 {
        vec![p.from]
    } else {
        (0..n).map(|i| p.at(i as f64 / (n - 1) as f64)).collect()
    })
}

/// The designs: one vector of values (in the parameters' order) per design.
pub fn designs(parameters: &[Parameter], sampling: Sampling) -> Result<Vec<Vec<f64>>, StudyError> {
    let d = parameters.len();
    let unit = match sampling {
        Sampling::Grid => {
            let axes: Vec<Vec<f64>> = parameters
                .iter()
                .map(grid_values)
                .collect::<Result<_, _>>()?;
            let total = axes
                .iter()
                .try_fold(1usize, |acc, a| acc.checked_mul(a.len()))
                .filter(|t| *t <= MAX_DESIGNS)
                .ok_or_else(|| too_many(&axes.iter().map(Vec::len).collect::<Vec<_>>()))?;
            let mut out = Vec::with_capacity(total);
            for flat in 0..total {
                let mut rest = flat;
                let mut v = vec![0.0; d];
                for (i, axis) in axes.iter().enumerate().rev() {
                    v[i] = axis[rest % axis.len()];
                    rest /= axis.len();
                }
                out.push(v);
            }
            return Ok(out);
        }
        Sampling::Lhs { samples, seed } => {
            check_samples(samples)?;
            latin_hypercube(d, samples, seed)
        }
        Sampling::Sobol { samples, seed } => {
            check_samples(samples)?;
            sobol(d, samples, seed)?
        }
    };
    Ok(unit
        .into_iter()
        .map(|u| parameters.iter().zip(u).map(|(p, x)| p.at(x)).collect())
        .collect())
}

fn too_many(axes: &[usize]) -> StudyError {
    StudyError::Argument(format!(
        "the grid {} has more than {MAX_DESIGNS} designs",
        axes.iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(" x ")
    ))
}

fn check_samples(samples: usize) -> Result<(), StudyError> {
    if samples == 0 || samples > MAX_DESIGNS {
        return Err(StudyError::Argument(format!(
            "--samples {samples}: give 1 to {MAX_DESIGNS} designs"
        )));
    }
    Ok(())
}

/// A Latin hypercube in the unit cube: in every dimension each of the `n` strata
/// `[i/n, (i+1)/n)` holds exactly one point.
pub fn latin_hypercube(dimensions: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut columns = Vec::with_capacity(dimensions);
    for _ in 0..dimensions {
        let mut strata: Vec<usize> = (0..n).collect();
        strata.shuffle(&mut rng);
        let column: Vec<f64> = strata
            .into_iter()
            .map(|s| (s as f64 + rng.random::<f64>()) / n as f64)
            .collect();
        columns.push(column);
    }
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// The first `n` points of an Owen-scrambled Sobol sequence in the unit cube.
pub fn sobol(dimensions: usize, n: usize, seed: u64) -> Result<Vec<Vec<f64>>, StudyError> {
    if dimensions > sobol_burley::NUM_DIMENSIONS as usize {
        return Err(StudyError::Argument(format!(
            "a Sobol design has at most {} parameters, not {dimensions}",
            sobol_burley::NUM_DIMENSIONS
        )));
    }
    let n32 = u32::try_from(n)
        .map_err(|_| StudyError::Argument(format!("--samples {n}: too many for Sobol")))?;
    // The scrambling seed is 32 bits: fold the 64-bit seed.
    let seed32 = (seed ^ (seed >> 32)) as u32;
    Ok((0..n32)
        .map(|i| {
            (0..dimensions as u32)
                .map(|dim| f64::from(sobol_burley::sample(i, dim, seed32)))
                .collect()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Parameter {
        Parameter::parse(text, "--param").unwrap()
    }

    #[test]
    fn a_grid_is_every_combination_first_parameter_outermost() {
        let ps = [p("a.k=0:10:3"), p("b.c=1:2:2")];
        let d = designs(&ps, Sampling::Grid).unwrap();
        assert_eq!(d.len(), 6);
        assert_eq!(d[0], [0.0, 1.0]);
        assert_eq!(d[1], [0.0, 2.0]);
        assert_eq!(d[2], [5.0, 1.0]);
        assert_eq!(d[5], [10.0, 2.0]);
        assert!(designs(&[p("a.k=0:10")], Sampling::Grid).is_err());
    }

    #[test]
    fn a_latin_hypercube_has_one_design_per_stratum_and_repeats_with_its_seed() {
        let n = 37;
        let u = latin_hypercube(3, n, 7);
        for dim in 0..3 {
            let mut strata: Vec<usize> = u.iter().map(|x| (x[dim] * n as f64) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
        assert_eq!(u, latin_hypercube(3, n, 7));
        assert_ne!(u, latin_hypercube(3, n, 8));
    }

    #[test]
    fn sobol_points_stay_in_bounds_fill_the_cube_evenly_and_repeat_with_their_seed() {
        let ps = [p("a.k=100:200"), p("b.c=-1:1")];
        let s = Sampling::Sobol {
            samples: 256,
            seed: 3,
        };
        let d = designs(&ps, s).unwrap();
        assert_eq!(d.len(), 256);
        assert!(
            d.iter()
                .all(|v| (100.0..=200.0).contains(&v[0]) && (-1.0..=1.0).contains(&v[1]))
        );
        // A (0, m, 2)-net in base 2: each of the 16 x 16 cells holds exactly one point.
        let mut cells = [[0u32; 16]; 16];
        for v in &d {
            let i = (ps[0].fraction(v[0]) * 16.0) as usize;
            let j = (ps[1].fraction(v[1]) * 16.0) as usize;
            cells[i.min(15)][j.min(15)] += 1;
        }
        assert!(cells.iter().flatten().all(|c| *c == 1), "{cells:?}");
        assert_eq!(d, designs(&ps, s).unwrap());
    }
}
