//! The FMI 3.0 functions truckride's FMU does not offer (model exchange, scheduled
//! execution, event mode, clocks, types it has no variable of, derivatives, serialised
//! states): each an FMI error with its reason, as the model description declares.

use std::ffi::c_void;

use truckride::cosim::CoSimError;

use super::{FmuState, Instance, ValueReference, handle};
use crate::slave::guard;

macro_rules! unsupported {
    ($name:ident, $what:literal $(, $arg:ty)*) => {
        /// Not supported (the model description declares so).
        ///
        /// # Safety
        /// `c` is null or an instance of ours.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: Instance $(, _: $arg)*) -> i32 {
            unsafe {
                guard(handle(c), |_| {
                    Err(CoSimError::Use(concat!($what, " is not supported by truckride's FMU").into()))
                }) as i32
            }
        }
    };
}

/// Getters and setters of types the FMU has no variable of.
macro_rules! no_type {
    ($($name:ident),*) => {
        $(unsupported!($name, "a variable of this type (the FMU has Float64, Boolean and String ones)", *const ValueReference, usize, *mut c_void, usize);)*
    };
}

no_type!(
    fmi3GetFloat32,
    fmi3GetInt8,
    fmi3GetUInt8,
    fmi3GetInt16,
    fmi3GetUInt16,
    fmi3GetInt32,
    fmi3GetUInt32,
    fmi3GetInt64,
    fmi3GetUInt64,
    fmi3SetFloat32,
    fmi3SetInt8,
    fmi3SetUInt8,
    fmi3SetInt16,
    fmi3SetUInt16,
    fmi3SetInt32,
    fmi3SetUInt32,
    fmi3SetInt64,
    fmi3SetUInt64
);
unsupported!(
    fmi3GetBinary,
    "a binary variable",
    *const ValueReference,
    usize,
    *mut usize,
    *mut c_void,
    usize
);
unsupported!(
    fmi3SetBinary,
    "a binary variable",
    *const ValueReference,
    usize,
    *const usize,
    *const c_void,
    usize
);
unsupported!(
    fmi3GetClock,
    "a clock",
    *const ValueReference,
    usize,
    *mut bool
);
unsupported!(
    fmi3SetClock,
    "a clock",
    *const ValueReference,
    usize,
    *const bool
);
unsupported!(fmi3EnterEventMode, "event mode");
unsupported!(
    fmi3EnterStepMode,
    "event mode (the FMU is in step mode after initialisation)"
);
unsupported!(fmi3EnterConfigurationMode, "configuration mode");
unsupported!(fmi3ExitConfigurationMode, "configuration mode");
unsupported!(fmi3EvaluateDiscreteStates, "event mode");
unsupported!(
    fmi3UpdateDiscreteStates,
    "event mode",
    *mut bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64
);
unsupported!(
    fmi3GetNumberOfVariableDependencies,
    "variable dependencies",
    ValueReference,
    *mut usize
);
unsupported!(
    fmi3GetVariableDependencies,
    "variable dependencies",
    ValueReference,
    *mut usize,
    *mut ValueReference,
    *mut usize,
    *mut c_void,
    usize
);
unsupported!(
    fmi3SerializedFMUStateSize,
    "serialising the FMU state",
    FmuState,
    *mut usize
);
unsupported!(
    fmi3SerializeFMUState,
    "serialising the FMU state",
    FmuState,
    *mut u8,
    usize
);
unsupported!(
    fmi3DeserializeFMUState,
    "serialising the FMU state",
    *const u8,
    usize,
    *mut FmuState
);
unsupported!(
    fmi3GetDirectionalDerivative,
    "a directional derivative",
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const f64,
    usize,
    *mut f64,
    usize
);
unsupported!(
    fmi3GetAdjointDerivative,
    "an adjoint derivative",
    *const ValueReference,
    usize,
    *const ValueReference,
    usize,
    *const f64,
    usize,
    *mut f64,
    usize
);
unsupported!(
    fmi3GetOutputDerivatives,
    "an output derivative",
    *const ValueReference,
    usize,
    *const i32,
    *mut f64,
    usize
);
unsupported!(
    fmi3GetIntervalDecimal,
    "a clock",
    *const ValueReference,
    usize,
    *mut f64,
    *mut i32
);
unsupported!(
    fmi3GetIntervalFraction,
    "a clock",
    *const ValueReference,
    usize,
    *mut u64,
    *mut u64,
    *mut i32
);
unsupported!(
    fmi3GetShiftDecimal,
    "a clock",
    *const ValueReference,
    usize,
    *mut f64
);
unsupported!(
    fmi3GetShiftFraction,
    "a clock",
    *const ValueReference,
    usize,
    *mut u64,
    *mut u64
);
unsupported!(
    fmi3SetIntervalDecimal,
    "a clock",
    *const ValueReference,
    usize,
    *const f64
);
unsupported!(
    fmi3SetIntervalFraction,
    "a clock",
    *const ValueReference,
    usize,
    *const u64,
    *const u64
);
unsupported!(
    fmi3SetShiftDecimal,
    "a clock",
    *const ValueReference,
    usize,
    *const f64
);
unsupported!(
    fmi3SetShiftFraction,
    "a clock",
    *const ValueReference,
    usize,
    *const u64,
    *const u64
);
unsupported!(
    fmi3ActivateModelPartition,
    "scheduled execution",
    ValueReference,
    f64
);
unsupported!(fmi3EnterContinuousTimeMode, "model exchange");
unsupported!(
    fmi3CompletedIntegratorStep,
    "model exchange",
    bool,
    *mut bool,
    *mut bool
);
unsupported!(fmi3SetTime, "model exchange", f64);
unsupported!(fmi3SetContinuousStates, "model exchange", *const f64, usize);
unsupported!(
    fmi3GetContinuousStateDerivatives,
    "model exchange",
    *mut f64,
    usize
);
unsupported!(fmi3GetEventIndicators, "model exchange", *mut f64, usize);
unsupported!(fmi3GetContinuousStates, "model exchange", *mut f64, usize);
unsupported!(
    fmi3GetNominalsOfContinuousStates,
    "model exchange",
    *mut f64,
    usize
);
unsupported!(fmi3GetNumberOfEventIndicators, "model exchange", *mut usize);
unsupported!(
    fmi3GetNumberOfContinuousStates,
    "model exchange",
    *mut usize
);
