//! A law's force over one physics step where the step meets a kink or a jump in it (a stop
//! met, a tyre landing): the exact mean along the step's straight path, from the law's
//! energy (its force's antiderivative), in place of the force at the step's middle.

/// The mean force over a physics step of a law whose force has a kink at `edges` (a stop's
/// clearance, a tyre's contact), for a deflection `d` at the step's middle sweeping
/// `swept_m` (its rate times the step) over the step: where the step's straight path `d -+ swept / 2` crosses an
/// edge, the exact mean along it from the law's energy, `-(V(d+) - V(d-)) / (d+ - d-)`;
/// elsewhere the force at `d`. Symplectic Euler's velocity update at one instant is the
/// impulse of the step centred on it: a stop met within the step then acts for the part of
/// the step it is met in, where the force at the middle makes each engagement's impulse
/// wrong by the stiffness jump times the rate times the step squared. `swept_m = 0` is the
/// force at `d`.
pub fn mean_over_step(
    d: f64,
    swept_m: f64,
    edges: &[f64],
    force_n: impl Fn(f64) -> f64,
    energy_j: impl Fn(f64) -> f64,
) -> f64 {
    let half = 0.5 * swept_m.abs();
    let (low, high) = (d - half, d + half);
    if edges.iter().any(|&edge| low < edge && edge < high) {
        -(energy_j(high) - energy_j(low)) / (high - low)
    } else {
        force_n(d)
    }
}
