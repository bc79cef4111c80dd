//! A displacement-controlled servo-hydraulic actuator under a plate: a position loop, a
//! servo-valve and the oil column (Merritt, *Hydraulic Control Systems*, 1967, ch. 5-7).
//!
//! With `x` the plate's displacement, `x_c` the command, `u = Q / A` the valve's flow
//! over the piston area (a velocity), `P` the load pressure across the piston:
//!
//! ```text
//!     controller    u_c = K_p (x_c - x) + K_i integral(x_c - x) dt,   |u_c| <= v_max
//!     servo-valve   tau du/dt + u = u_c                                (first order)
//!     oil column    V_t / (4 beta) dP/dt = A u - K_c P - A dx/dt,      |P| <= P_s
//!     plate         M d2x/dt2 = A P + F_load - M g
//! ```
//!
//! The valve's rated flow gives the velocity limit (`v_max = Q_max / A`), the supply
//! pressure the force limit (`A P_s`, the relief valve), and the joint's end stops the
//! stroke. Without load, valve and loop the actuator is the integrator times second order
//! of Merritt's form, `x / u = w_h^2 / (s (s^2 + 2 z_h w_h s + w_h^2))`, with the oil
//! column's frequency `w_h = sqrt(4 beta A^2 / (V_t M))` and damping
//! `z_h = K_c / A sqrt(beta M / V_t)` (from the leakage past the piston and the valve's
//! flow-pressure coefficient).
//!
//! In a step of `h` the valve is integrated exactly (first order with its command held),
//! and the oil column with the plate by the trapezoidal rule on the pressure with the
//! plate's own update (rapier's: `v1 = v0 + h F / M`, `x1 = x0 + h v1`), solved together
//! so that the stiff oil column (100-200 Hz) is stable at any step.

use nalgebra::Complex;

/// The servo's parameters, as the rig file gives them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoParameters {
    /// Supply pressure, Pa (with the joint's effort, it sets the piston area).
    pub supply_pressure_pa: f64,
    /// Effective bulk modulus of the oil with its hoses and entrained air, Pa.
    pub bulk_modulus_pa: f64,
    /// Oil volume outside the swept volume (hoses, manifold, end clearances), m^3.
    pub dead_volume_m3: f64,
    /// Damping ratio of the oil column (leakage and the valve's flow-pressure
    /// coefficient).
    pub hydraulic_damping_ratio: f64,
    /// The servo-valve's bandwidth, Hz: the corner of its first-order response.
    pub valve_bandwidth_hz: f64,
    /// Proportional gain of the position loop, 1/s (plate velocity per metre of error).
    pub position_gain_1_s: f64,
    /// Integral gain of the position loop, 1/s^2 (it removes the droop the leakage
    /// would leave under the static load).
    pub integral_gain_1_s2: f64,
}

/// Errors in a servo's parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {problem}")]
pub struct ServoError {
    /// The parameter.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is allowed.
    pub problem: String,
}

impl ServoParameters {
    /// Checks every parameter.
    pub fn check(&self) -> Result<(), ServoError> {
        let positive = [
            ("supply_pressure_pa", self.supply_pressure_pa),
            ("bulk_modulus_pa", self.bulk_modulus_pa),
            ("valve_bandwidth_hz", self.valve_bandwidth_hz),
            ("position_gain_1_s", self.position_gain_1_s),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ServoError {
                    field,
                    value,
                    problem: "must be a positive number".into(),
                });
            }
        }
        let non_negative = [
            ("dead_volume_m3", self.dead_volume_m3),
            ("hydraulic_damping_ratio", self.hydraulic_damping_ratio),
            ("integral_gain_1_s2", self.integral_gain_1_s2),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ServoError {
                    field,
                    value,
                    problem: "must be zero or a positive number".into(),
                });
            }
        }
        Ok(())
    }

    /// Sets one parameter by name.
    pub fn set(&mut self, field: &str, value: f64) -> Result<(), String> {
        let slot = match field {
            "supply_pressure_pa" => &mut self.supply_pressure_pa,
            "bulk_modulus_pa" => &mut self.bulk_modulus_pa,
            "dead_volume_m3" => &mut self.dead_volume_m3,
            "hydraulic_damping_ratio" => &mut self.hydraulic_damping_ratio,
            "valve_bandwidth_hz" => &mut self.valve_bandwidth_hz,
            "position_gain_1_s" => &mut self.position_gain_1_s,
            "integral_gain_1_s2" => &mut self.integral_gain_1_s2,
            _ => return Err(format!("the servo has no parameter '{field}'")),
        };
        *slot = value;
        Ok(())
    }
}

/// A servo-hydraulic actuator: its parameters with the plate it drives and its limits,
/// and the constants they give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoActuator {
    /// Its parameters.
    pub parameters: ServoParameters,
    /// Moving mass: plate, wheel pan, piston, rod, load cell, kg.
    pub moving_mass_kg: f64,
    /// Piston area, m^2 (force limit over supply pressure).
    pub piston_area_m2: f64,
    /// Trapped oil volume: the swept volume and the dead volume, m^3.
    pub trapped_volume_m3: f64,
    /// Valve flow limit as a piston velocity, m/s.
    pub max_velocity_m_s: f64,
    /// Oil column stiffness `4 beta A^2 / V_t`, N/m.
    pub oil_stiffness_n_m: f64,
    /// Flow-pressure coefficient giving the damping ratio, m^3/(s Pa).
    pub leakage_m3_s_pa: f64,
    /// Valve time constant, s.
    pub valve_time_constant_s: f64,
}

impl ServoActuator {
    /// The actuator of a plate of mass `moving_mass_kg` with a force limit (N), a velocity
    /// limit (m/s) and a stroke (m, end to end).
    pub fn new(
        parameters: ServoParameters,
        moving_mass_kg: f64,
        max_force_n: f64,
        max_velocity_m_s: f64,
        stroke_m: f64,
    ) -> Self {
        let p = parameters;
        let area = max_force_n / p.supply_pressure_pa;
        let volume = area * stroke_m + p.dead_volume_m3;
        let k = 4.0 * p.bulk_modulus_pa * area * area / volume;
        let w_h = (k / moving_mass_kg).sqrt();
        ServoActuator {
            parameters,
            moving_mass_kg,
            piston_area_m2: area,
            trapped_volume_m3: volume,
            max_velocity_m_s,
            oil_stiffness_n_m: k,
            leakage_m3_s_pa: 2.0 * p.hydraulic_damping_ratio * area * area / (moving_mass_kg * w_h),
            valve_time_constant_s: 1.0 / (std::f64::consts::TAU * p.valve_bandwidth_hz),
        }
    }

    /// The oil column's natural frequency with the moving mass, Hz.
    pub fn oil_column_hz(&self) -> f64 {
        (self.oil_stiffness_n_m / self.moving_mass_kg).sqrt() / std::f64::consts::TAU
    }

    /// Largest force, N.
    pub fn max_force_n(&self) -> f64 {
        self.piston_area_m2 * self.parameters.supply_pressure_pa
    }

    /// The state holding the plate still at its design height under a static load
    /// `load_n` (N, the wheel's weight on the plate, plus the plate's own `M g`): the
    /// pressure that carries it, the valve's flow that makes up the leakage, and the
    /// integrator that asks for that flow.
    pub fn at_rest(&self, load_n: f64) -> ServoState {
        let pressure = load_n / self.piston_area_m2;
        let flow = self.leakage_m3_s_pa * pressure / self.piston_area_m2;
        let ki = self.parameters.integral_gain_1_s2;
        ServoState {
            valve_m_s: flow,
            pressure_pa: pressure,
            error_integral_m_s: if ki > 0.0 { flow / ki } else { 0.0 },
            force_n: load_n,
            saturated: false,
        }
    }

    /// The closed-loop response of the plate's displacement to the command at angular
    /// frequency `w` (rad/s), with a load whose force on the plate is `-z(w) x` (its
    /// dynamic stiffness, N/m, zero for a bare plate):
    /// `A^2 V C / ((M s^2 + Z)(s / a + K_c) + A^2 s + A^2 V C)`, `a = 4 beta / V_t`,
    /// `V = 1 / (tau s + 1)`, `C = K_p + K_i / s`.
    pub fn closed_loop(&self, w: f64, z: Complex<f64>) -> Complex<f64> {
        let t = self.loop_terms(w);
        t.drive / ((t.mass + z) * t.compliance + t.flow + t.drive)
    }

    /// The terms of the actuator's equation at angular frequency `w` (rad/s), for loads
    /// that couple several plates: with `F` the load's force on the plate,
    /// `(mass X - F) compliance + flow X = drive (X_c - X)`.
    pub fn loop_terms(&self, w: f64) -> LoopTerms {
        let s = Complex::new(0.0, w);
        let p = &self.parameters;
        let a2 = self.piston_area_m2 * self.piston_area_m2;
        let valve = 1.0 / (s * self.valve_time_constant_s + 1.0);
        let controller = p.position_gain_1_s + p.integral_gain_1_s2 / s;
        LoopTerms {
            mass: s * s * self.moving_mass_kg,
            compliance: s * self.trapped_volume_m3 / (4.0 * p.bulk_modulus_pa)
                + self.leakage_m3_s_pa,
            flow: s * a2,
            drive: valve * controller * a2,
        }
    }

    /// One step of `h` seconds from `state` with the command (`command_m`, m, and its
    /// rate, m/s) at the step's start, the plate at `x_m` (m, from its design height)
    /// moving at `v_m_s` (m/s, its velocity over the last step), and `external_n` (N) the
    /// other forces on it over the step (the tyre's and its weight). Returns the next
    /// state, whose `force_n` is the actuator's force to apply over the step.
    ///
    /// The controller acts on the error at the middle of the step (command and plate a
    /// half step ahead at their rates): a loop sampled at the step's start would lag by
    /// half a step, an error of the time step, not of the rig (a real controller runs at
    /// some kHz).
    ///
    /// The ends of stroke `stroke_m` (lower, upper, m) are hard stops: a step that would
    /// carry the plate past one ends on it, the cylinder's end taking what the oil does
    /// not (that force is part of `force_n`: the rod's).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        state: &ServoState,
        command_m: f64,
        command_rate_m_s: f64,
        x_m: f64,
        v_m_s: f64,
        external_n: f64,
        stroke_m: (f64, f64),
        h: f64,
    ) -> ServoState {
        let p = &self.parameters;
        let (area, mass) = (self.piston_area_m2, self.moving_mass_kg);
        // Controller, with the valve's flow limit (no integration while saturated).
        let error = (command_m + 0.5 * h * command_rate_m_s) - (x_m + 0.5 * h * v_m_s);
        let mut integral = state.error_integral_m_s + error * h;
        let mut wanted = p.position_gain_1_s * error + p.integral_gain_1_s2 * integral;
        let vmax = self.max_velocity_m_s;
        let saturated = wanted.abs() > vmax;
        if saturated {
            integral = state.error_integral_m_s;
            wanted = wanted.clamp(-vmax, vmax);
        }
        // Valve: exact first order over the step, its mean flow and its end value.
        let tau = self.valve_time_constant_s;
        let decay = (-h / tau).exp();
        let valve_end = wanted + (state.valve_m_s - wanted) * decay;
        let valve_mean = wanted + (state.valve_m_s - wanted) * tau / h * (1.0 - decay);
        // Oil column and plate together: trapezoidal pressure, the plate's update.
        let a = 4.0 * p.bulk_modulus_pa / self.trapped_volume_m3;
        let g = a * h * self.leakage_m3_s_pa / 2.0 + a * area * area * h * h / (2.0 * mass);
        let rhs = state.pressure_pa * (1.0 - g)
            + a * h * area * (valve_mean - v_m_s - h * external_n / mass);
        let ps = p.supply_pressure_pa;
        let mut pressure = (rhs / (1.0 + g)).clamp(-ps, ps);
        let mut force = area * 0.5 * (state.pressure_pa + pressure);
        // The end of stroke: the velocity that lands the plate on it, the oil column with
        // that velocity, and the end cap's force for the rest.
        let v_free = v_m_s + h * (force + external_n) / mass;
        let x_free = x_m + h * v_free;
        let end = if x_free > stroke_m.1 {
            Some(stroke_m.1)
        } else if x_free < stroke_m.0 {
            Some(stroke_m.0)
        } else {
            None
        };
        if let Some(end) = end {
            let v1 = (end - x_m) / h;
            let c = a * h * self.leakage_m3_s_pa / 2.0;
            pressure = ((state.pressure_pa * (1.0 - c) + a * h * area * (valve_mean - v1))
                / (1.0 + c))
                .clamp(-ps, ps);
            // The rod's force: whatever gives the plate that velocity.
            force = mass * (v1 - v_m_s) / h - external_n;
        }
        ServoState {
            valve_m_s: valve_end,
            pressure_pa: pressure,
            error_integral_m_s: integral,
            force_n: force,
            saturated: saturated || pressure.abs() >= ps || end.is_some(),
        }
    }
}

/// The terms of an actuator's equation in the frequency domain (see
/// [`ServoActuator::loop_terms`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopTerms {
    /// `M s^2`, N/m.
    pub mass: Complex<f64>,
    /// The oil column's compliance with the leakage, `s V_t / (4 beta) + K_c`, m^3/(s Pa).
    pub compliance: Complex<f64>,
    /// The piston's displacement of oil, `A^2 s`.
    pub flow: Complex<f64>,
    /// Controller and valve, `A^2 V C`.
    pub drive: Complex<f64>,
}

/// The changing state of one actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoState {
    /// The valve's flow as a piston velocity, m/s.
    pub valve_m_s: f64,
    /// Load pressure across the piston, Pa.
    pub pressure_pa: f64,
    /// Integral of the position error, m s.
    pub error_integral_m_s: f64,
    /// The actuator's force over the last step, N.
    pub force_n: f64,
    /// Whether the valve or the pressure was at its limit in the last step.
    pub saturated: bool,
}
