"""Karnopp's skyhook as a semi-active damper's force: the law both skyhook FMUs
(`skyhook_damper.py`, FMI 2.0; `skyhook_damper3.py`, FMI 3.0) compute, as truckride's
built-in `skyhook` law does (`src/elements/semi_active.rs`; Karnopp, Crosby and Harwood
1974). Bundled into each FMU by `build.py`.

    demand = -c_sky v_child
    c = clamp(-demand / rate, c_min, c_max) where demand * rate < 0 (c_max when on-off),
        else c_min
    force_n = clamp(-c rate, -force_max_n, force_max_n)

The FMUs' variables are declared here once: their inputs (truckride's force-element
contract), their tunable parameters with their defaults (N s/m; on_off 1 or 0; N), and the
output.
"""

INPUTS = ("rate_m_s", "child_velocity_m_s")
PARAMETERS = {"c_sky": 4000.0, "c_min": 300.0, "c_max": 6000.0, "on_off": 0.0, "force_max_n": 1.0e12}
OUTPUT = "force_n"


def start(fmu):
    """Gives an FMU instance its variables at their start values."""
    for name in INPUTS:
        setattr(fmu, name, 0.0)
    for name, value in PARAMETERS.items():
        setattr(fmu, name, value)
    setattr(fmu, OUTPUT, 0.0)


def step(fmu):
    """One communication step: the force from the inputs and parameters."""
    fmu.force_n = skyhook_force(
        fmu.c_sky, fmu.c_min, fmu.c_max, fmu.on_off, fmu.force_max_n,
        fmu.rate_m_s, fmu.child_velocity_m_s,
    )


def skyhook_force(c_sky, c_min, c_max, on_off, force_max_n, rate, child_velocity):
    """The damper's force on the child along the extension, N."""
    demand = -c_sky * child_velocity
    if demand * rate >= 0.0:
        c = c_min
    elif on_off != 0.0:
        c = c_max
    else:
        c = min(max(-demand / rate, c_min), c_max)
    return min(max(-c * rate, -force_max_n), force_max_n)
