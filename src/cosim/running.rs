//! A running instance's simulation side: the truck built on its rig, its communication
//! steps in whole physics steps (with the recording taken as `run` takes it), the outputs
//! read ahead at the instance's time, and the command watched as a run watches its own.

use super::CoSimError;
use super::build::Built;
use super::recording::Take;
use crate::excitation::PlateMotion;
use crate::limits::PLAUSIBLE_PLATE_DISPLACEMENT_M;
use crate::multibody::{Channels, Frame, Simulation};
use crate::rig::{LimitMonitor, LimitSource, OnLimit, Rig};
use crate::vehicle::{MAX_PLATES, PerPlate, Plate, Truck};

/// What a running instance has: its simulation, its outputs and the time.
pub(super) struct Running {
    pub(super) sim: Simulation,
    pub(super) truck: Truck,
    pub(super) rig: Rig,
    /// The recording being taken, if `recording_path` is set.
    pub(super) take: Option<Take>,
    pub(super) channels: Channels,
    /// The last reading, in `channels` order.
    pub(super) outputs: Vec<f64>,
    /// Whether `outputs` are of the instance's time with the inputs as they are.
    pub(super) current: bool,
    /// Time since the start, s (whole physics steps).
    pub(super) time_s: f64,
    /// The command against the rig's limits, as a run checks its command.
    pub(super) command_limits: LimitMonitor,
    /// Whether a plate's input was said to look like millimetres.
    pub(super) implausible: PerPlate<bool>,
}

impl Running {
    /// Watches the plates' command at `t_s` (the master's time) as a run watches its
    /// command: a limit of the rig exceeded for the first time is a warning (an error with
    /// `on_limit = "abort"`), a displacement beyond any rig's stroke a warning that asks
    /// whether the values are in mm.
    pub(super) fn watch_command(
        &mut self,
        command: &PerPlate<PlateMotion>,
        t_s: f64,
    ) -> Result<Vec<String>, String> {
        let mut warnings = Vec::new();
        for (k, m) in command.iter().enumerate().take(self.rig.plates.len()) {
            let plate = self.rig.plates.name(Plate::at(k));
            let first = self.command_limits.observe(
                k,
                t_s,
                [Some(m.displacement_m), Some(m.velocity_m_s), None, None],
            );
            if first {
                for e in self
                    .command_limits
                    .exceeded()
                    .into_iter()
                    .filter(|e| e.plate == plate && e.first_s == t_s)
                {
                    if self.rig.on_limit == OnLimit::Abort {
                        return Err(format!(
                            "rig limit exceeded, run stopped (on_limit = \"abort\"): {}",
                            e.describe()
                        ));
                    }
                    warnings.push(format!("rig: {}", e.describe()));
                }
            }
            if !self.implausible[k] && m.displacement_m.abs() > PLAUSIBLE_PLATE_DISPLACEMENT_M {
                self.implausible[k] = true;
                warnings.push(format!(
                    "plate.{plate} asks for {} m at t = {t_s} s, more than a rig's stroke (about {PLAUSIBLE_PLATE_DISPLACEMENT_M} m at most): are the values in mm?",
                    m.displacement_m
                ));
            }
        }
        Ok(warnings)
    }
}

impl Running {
    /// A simulation just built, at rest at the start.
    pub(super) fn new(built: Built, take: Option<Take>) -> Self {
        let channels = built.sim.channels();
        let command_limits =
            LimitMonitor::new(&built.rig.plates, built.rig.limits(), LimitSource::Command);
        Running {
            outputs: vec![0.0; channels.names().len()],
            sim: built.sim,
            truck: built.truck,
            rig: built.rig,
            take,
            channels,
            current: false,
            time_s: 0.0,
            command_limits,
            implausible: [false; MAX_PLATES],
        }
    }

    /// `steps` physics steps with `command` held, each recorded where a recording is
    /// taken; the last step's watch (a divergence stops here, the outputs read or not).
    pub(super) fn advance_by(
        &mut self,
        command: &PerPlate<PlateMotion>,
        steps: u64,
    ) -> Result<(), CoSimError> {
        let dt = self.sim.time_step_s();
        for _ in 0..steps {
            if let Some(take) = self.take.as_mut() {
                let n = self.sim.state().steps;
                if n.is_multiple_of(take.animation_every) {
                    take.frames.push(Frame {
                        time_s: n as f64 * dt,
                        poses: self.sim.poses(command),
                    });
                }
                self.sim.advance(command, command)?;
                let o = self.sim.observe()?;
                self.sim.record(&mut take.recorder, &o);
            } else {
                self.sim.advance(command, command)?;
            }
        }
        self.sim.observe()?;
        Ok(())
    }

    /// The outputs at the instance's time: the reading of the physics step `command`
    /// would take from there, the simulation put back after it (its FMU elements, stepped
    /// once, give the same answer to the step taken for good).
    pub(super) fn read_ahead(&mut self, command: &PerPlate<PlateMotion>) -> Result<(), CoSimError> {
        let before = self.sim.preview_snapshot();
        let preview = (|| {
            self.sim.advance(command, command)?;
            let o = self.sim.observe()?;
            self.sim.row(&self.channels, &o, &mut self.outputs);
            Ok::<(), CoSimError>(())
        })();
        self.sim.restore(&before)?;
        preview?;
        self.current = true;
        Ok(())
    }

    /// The recording's last sample, at the end, as a run has it: the step from there with
    /// `command`, read ahead and undone, and its pose.
    pub(super) fn record_last(
        &mut self,
        take: &mut Take,
        command: &PerPlate<PlateMotion>,
    ) -> Result<(), CoSimError> {
        let n = self.sim.state().steps;
        let before = self.sim.preview_snapshot();
        let pose = n
            .is_multiple_of(take.animation_every)
            .then(|| self.sim.poses(command));
        let last = self
            .sim
            .advance(command, command)
            .and_then(|()| self.sim.observe());
        if let Ok(o) = last {
            self.sim.record(&mut take.recorder, &o);
            if let Some(poses) = pose {
                take.frames.push(Frame {
                    time_s: n as f64 * self.sim.time_step_s(),
                    poses,
                });
            }
        }
        self.sim.restore(&before)?;
        Ok(())
    }
}
