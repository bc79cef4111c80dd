"""Builds the FMUs the truck files use from their Python sources: `skyhook_damper.fmu`
(FMI 2.0, PyPI `pythonfmu`) and `skyhook_damper3.fmu` (FMI 3.0, PyPI `pythonfmu3`), next
to this script (or into the folder given). An FMU built this way runs Python inside the
process that loads it.

    python3 -m pip install pythonfmu pythonfmu3
    python3 models/fmu/build.py [FOLDER]
"""

import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
SOURCES = {"skyhook_damper.py": "pythonfmu", "skyhook_damper3.py": "pythonfmu3"}


def main() -> int:
    dest = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else HERE
    dest.mkdir(parents=True, exist_ok=True)
    for source, tool in SOURCES.items():
        subprocess.run(
            # The law both share goes into each FMU as a project file.
            # --handle-state: the FMU can get and set its state, so that a truck holding it
            # can be rolled back (a co-simulation master's get and set FMU state).
            [sys.executable, "-m", tool, "build", "-f", str(HERE / source), "-d", str(dest),
             "--handle-state", str(HERE / "skyhook_law.py")],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        # pythonfmu names the FMU after the class; truckride's files name it after the source.
        built = {"skyhook_damper.py": "SkyhookDamper.fmu", "skyhook_damper3.py": "SkyhookDamper3.fmu"}[source]
        (dest / built).replace(dest / source.replace(".py", ".fmu"))
        print(dest / source.replace(".py", ".fmu"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
