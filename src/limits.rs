//! Limits on what one run may ask for (checked before anything is allocated), and the
//! bounds beyond which legal input is only implausible (a warning, and the run goes on).
//! A leaf module: it imports nothing of the project. The README lists these.

/// Longest simulated time of one run, s (an hour of rig time; split longer tests).
pub const MAX_DURATION_S: f64 = 3600.0;
/// Most output samples of one run (an hour at 500 Hz is 1.8 million). Each model keeps
/// about 200 channels of this length in memory.
pub const MAX_OUTPUT_SAMPLES: f64 = 2.0e6;
/// Most physics steps of one multibody run (ten minutes at 10 us).
pub const MAX_PHYSICS_STEPS: f64 = 6.0e7;
/// Most lines a multisine may have: each is a sine evaluated on every plate at every
/// physics step (20 000 lines are a 200 s period over 0.5-100 Hz).
pub const MAX_MULTISINE_LINES: f64 = 2.0e4;
/// Smallest physics step, s.
pub const MIN_TIME_STEP_S: f64 = 1.0e-6;
/// Most samples of a generated random road (both tracks).
pub const MAX_ROAD_SAMPLES: f64 = 1.0e8;
/// Most samples of one enveloped track (16 bytes each, and a height field of as many
/// columns while it is made).
pub const MAX_ENVELOPE_SAMPLES: f64 = 2.0e7;

/// A static deflection beyond this is implausible for any element of a truck, m (a soft
/// air-sprung seat or cab sags less than 0.15 m).
pub const PLAUSIBLE_STATIC_DEFLECTION_M: f64 = 0.3;
/// An acceleration beyond this is implausible for a vehicle occupant (about 10 g), m/s^2:
/// a measured file that reaches it holds a spike, or values in another unit (mm/s^2).
pub const PLAUSIBLE_ACCELERATION_M_S2: f64 = 100.0;
/// Less measured time than this makes an ISO 2631-1 judgement doubtful, s (the standard
/// asks for enough to be typical of the exposure; its running r.m.s. alone spans 1 s).
pub const MIN_COMFORT_DURATION_S: f64 = 5.0;
/// A plate displacement beyond this is more than any shaker rig's stroke, m (road
/// simulators for trucks have strokes of about +-0.1 to +-0.15 m): a file in mm?
pub const PLAUSIBLE_PLATE_DISPLACEMENT_M: f64 = 0.5;
/// A plate displacement beyond this is refused, m: no rig moves a plate a metre, and a
/// value of 10 or 100 is millimetres typed as metres.
pub const MAX_PLATE_DISPLACEMENT_M: f64 = 1.0;
/// A plate velocity beyond this is more than a servo-hydraulic rig's plates reach, m/s.
pub const PLAUSIBLE_PLATE_VELOCITY_M_S: f64 = 3.0;
/// A driving speed beyond this is implausible for a heavy truck, km/h.
pub const PLAUSIBLE_SPEED_KMH: f64 = 150.0;
