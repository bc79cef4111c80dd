"""Karnopp's skyhook as a semi-active damper's force: the law both skyhook FMUs
(`skyhook_damper.py`, FMI 2.0; `skyhook_damper3.py`, FMI 3.0) compute, as truckride's
built-in `skyhook` law does (`src/elements/semi_active.rs`; Karnopp, Crosby and Harwood
1974). Bundled into each FMU by `build.py`.

    demand = -c_sky v_child
    c = clamp(-demand / rate, c_min, c_max) where demand * rate < 0 (c_max when on-off),
        else c_min
    force_n = clamp(-c rate, -force_max_n, force_max_n)
"""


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
