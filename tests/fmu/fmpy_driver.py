"""Drives a truckride FMU with FMPy (an FMI master no one here wrote) for tests/fmu.rs.

    validate FMU                               -> JSON list of FMPy's problems
    inputs FMU                                 -> JSON list of the input variables' names
    simulate FMU INPUTS.csv OUT.csv STEP_S [NAME=VALUE ...]
                                               -> every output at every communication
                                                  point, the inputs of that point set
                                                  before the outputs are read (direct
                                                  feedthrough), with parameters' start
                                                  values; FMI 2.0 and 3.0
    plain FMU INPUTS.csv OUT.csv STEP_S [NAME=VALUE ...]
                                               -> the same by FMPy's own simulate_fmu
                                                  (which reads the outputs before it
                                                  sets the next inputs)
    rollback FMU INPUTS.csv STEP_S SAVE_S END_S -> JSON: outputs after a state set back
    two FMU INPUTS.csv STEP_S NAME=VALUE OUT_A.csv OUT_B.csv
                                               -> two instances in one process, stepped
                                                  in turn, the second with NAME=VALUE
    bad FMU                                    -> JSON: status and messages of bad uses
    cross FMU INPUTS.csv STEP_S SAVE_S END_S NAME=VALUE
                                               -> JSON: a state of one instance set into
                                                  a second (same parameters) and a third
                                                  (NAME=VALUE): their runs from it
    leak FMU INPUTS.csv STEP_S                 -> JSON: the unpacked FMU folders left in
                                                  the temporary folder after an instance
                                                  whose state was never freed is freed

INPUTS.csv has a `time` column and one column per input, at the communication points.
"""
import json
import shutil
import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.util import write_csv
from fmpy.validation import validate_fmu


def read_inputs(path):
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    return data


def start_values(pairs):
    out = {}
    for p in pairs:
        name, value = p.split("=", 1)
        out[name] = {"true": True, "false": False}.get(value, None)
        if out[name] is None:
            try:
                out[name] = float(value)
            except ValueError:
                out[name] = value
    return out


def simulate(fmu, inputs_csv, out_csv, step, pairs):
    """A master that sets each communication point's inputs before it reads the outputs
    there (FMI's direct feedthrough), as `truckride run` samples the truck at that time."""
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    variables = {v.name: v for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    out_refs = [variables[n].valueReference for n in outputs]
    names = [n for n in inputs.dtype.names if n != "time"]
    in_refs = [variables[n].valueReference for n in names]
    starts = start_values(pairs)
    two = md.fmiVersion == "2.0"
    if two:
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="feedthrough")
        s.instantiate(loggingOn=True)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        set_real, get_real = s.setReal, s.getReal
    else:
        from fmpy.fmi3 import FMU3Slave
        s = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="feedthrough")
        s.instantiate(loggingOn=True)
        s.enterInitializationMode(startTime=0.0)
        set_real, get_real = s.setFloat64, s.getFloat64
    for name, value in starts.items():
        vr = [variables[name].valueReference]
        if isinstance(value, bool):
            s.setBoolean(vr, [value])
        elif isinstance(value, str):
            s.setString(vr, [value])
        else:
            set_real(vr, [float(value)])
    s.exitInitializationMode()
    rows = []
    for k in range(len(inputs)):
        t = k * step
        set_real(in_refs, [float(inputs[n][k]) for n in names])
        rows.append([t] + list(get_real(out_refs)))
        if k + 1 < len(inputs):
            s.doStep(currentCommunicationPoint=t, communicationStepSize=step)
    s.terminate()
    s.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    with open(out_csv, "w") as f:
        f.write(",".join(["time"] + outputs) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def plain(fmu, inputs_csv, out_csv, step, pairs):
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    result = simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=float(inputs["time"][-1]),
        step_size=step,
        output_interval=step,
        input=inputs,
        output=outputs,
        start_values=start_values(pairs),
    )
    write_csv(out_csv, result)


class Slave:
    """One FMI 2 instance, stepped by hand, its messages kept."""

    def __init__(self, unzipped, md, name, messages):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )

        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

        def logger(env, instance, status, category, message):
            messages.append((status, message.decode()))

        self._keep_logger = fmi2CallbackLoggerTYPE(logger)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = self._keep_logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, size: None)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        self.fmu.instantiate(callbacks=callbacks, loggingOn=True)
        self.messages = messages

    def outputs(self):
        names = [v.name for v in self.md.modelVariables if v.causality == "output"]
        return names, self.fmu.getReal([self.vr[n] for n in names])


def drive(slave, inputs, step, t_from, t_to, rows):
    """Steps from t_from to t_to with the input row at each point, keeping the outputs at
    each point after the first, read with that point's inputs set (direct feedthrough)."""
    names = [n for n in inputs.dtype.names if n != "time"]
    refs = [slave.vr[n] for n in names]
    t = t_from
    k = int(round(t_from / step))
    while t < t_to - 1e-9 * step:
        slave.fmu.setReal(refs, [float(inputs[n][k]) for n in names])
        slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        k += 1
        t = k * step
        if k < len(inputs):
            slave.fmu.setReal(refs, [float(inputs[n][k]) for n in names])
        rows.append(slave.outputs()[1])
    return t


def rollback(fmu, inputs_csv, step, save_s, end_s):
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    s = Slave(unzipped, md, "rollback", [])
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    drive(s, inputs, step, 0.0, save_s, [])
    state = s.fmu.getFMUstate()
    first, again = [], []
    drive(s, inputs, step, save_s, end_s, first)
    s.fmu.setFMUstate(state)
    drive(s, inputs, step, save_s, end_s, again)
    s.fmu.freeFMUstate(state)
    s.fmu.terminate()
    s.fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    a, b = np.array(first), np.array(again)
    print(json.dumps({
        "samples": len(first),
        "identical": bool(a.shape == b.shape and np.array_equal(a, b)),
        "max_abs_difference": float(np.max(np.abs(a - b))) if a.shape == b.shape else None,
        "moved": float(np.max(np.abs(a[-1] - a[0]))),
    }))


def two(fmu, inputs_csv, step, pair, out_a, out_b):
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    a = Slave(unzipped, md, "a", [])
    b = Slave(unzipped, md, "b", [])
    name, value = pair.split("=", 1)
    for s in (a, b):
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
    b.fmu.setReal([b.vr[name]], [float(value)])
    for s in (a, b):
        s.fmu.exitInitializationMode()
    rows = {"a": [], "b": []}
    stop = float(inputs["time"][-1])
    t = 0.0
    # In turn, one communication step each.
    k = 0
    while t < stop - 1e-9 * step:
        for key, s in (("a", a), ("b", b)):
            drive(s, inputs, step, t, t + step, rows[key])
        k += 1
        t = k * step
    names = a.outputs()[0]
    for key, path, s in (("a", out_a, a), ("b", out_b, b)):
        with open(path, "w") as f:
            f.write(",".join(["time"] + names) + "\n")
            for i, r in enumerate(rows[key]):
                f.write(",".join([repr((i + 1) * step)] + [repr(x) for x in r]) + "\n")
        s.fmu.terminate()
        s.fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)


def cross(fmu, inputs_csv, step, save_s, end_s, pair):
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    name, value = pair.split("=", 1)
    slaves = {}
    for key in ("a", "b", "c"):
        messages = []
        s = Slave(unzipped, md, key, messages)
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        if key == "c":
            s.fmu.setReal([s.vr[name]], [float(value)])
        s.fmu.exitInitializationMode()
        slaves[key] = s
    a, b, c = slaves["a"], slaves["b"], slaves["c"]
    drive(a, inputs, step, 0.0, save_s, [])
    state = a.fmu.getFMUstate()
    b.fmu.setFMUstate(state)
    from_a, from_b = [], []
    drive(a, inputs, step, save_s, end_s, from_a)
    drive(b, inputs, step, save_s, end_s, from_b)
    refused = status_of(lambda: c.fmu.setFMUstate(state))
    a.fmu.freeFMUstate(state)
    for s in slaves.values():
        s.fmu.terminate()
        s.fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    x, y = np.array(from_a), np.array(from_b)
    print(json.dumps({
        "samples": len(from_b),
        "identical": bool(x.shape == y.shape and np.array_equal(x, y)),
        "moved": float(np.max(np.abs(x[-1] - x[0]))),
        "other_parameters": refused,
        "other_messages": [m for _, m in c.messages],
    }))


def leak(fmu, inputs_csv, step):
    """Takes a state and never frees it, frees the instance, and lists what is left."""
    import glob
    import os
    inputs = read_inputs(inputs_csv)
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    s = Slave(unzipped, md, "leak", [])
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    drive(s, inputs, step, 0.0, 0.2, [])
    during = len(glob.glob(os.path.join(tempfile.gettempdir(), "truckride-fmu-*")))
    s.fmu.getFMUstate()
    s.fmu.getFMUstate()
    s.fmu.terminate()
    s.fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    after = len(glob.glob(os.path.join(tempfile.gettempdir(), "truckride-fmu-*")))
    print(json.dumps({"during": during, "after": after}))


def status_of(call):
    try:
        call()
        return "ok"
    except Exception as e:  # FMPy raises FMICallException with the status
        return type(e).__name__ + ": " + str(e)


def bad(fmu):
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    report = {}

    def case(name, body):
        messages = []
        report[name] = {"result": status_of(lambda: body(messages)), "messages": messages}

    def fresh(messages, name):
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

        def logger(env, instance, status, category, message):
            messages.append(message.decode())

        s._keep_logger = fmi2CallbackLoggerTYPE(logger)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = s._keep_logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, size: None)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        s.instantiate(callbacks=callbacks, loggingOn=True)
        return s

    def initialised(messages, name):
        s = fresh(messages, name)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    vr = {v.name: v.valueReference for v in md.modelVariables}
    case("unknown_reference", lambda m: initialised(m, "u").getReal([100000]))
    case("nan_input", lambda m: initialised(m, "n").setReal([vr["plate.front_left.displacement_m"]], [float("nan")]))
    case("step_not_whole", lambda m: initialised(m, "w").doStep(currentCommunicationPoint=0.0, communicationStepSize=0.003))
    case("step_before_initialisation", lambda m: fresh(m, "b").doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002))

    def diverges(m):
        s = initialised(m, "d")
        # A plate thrown 1000 m in one step.
        s.setReal([vr["plate.front_left.displacement_m"]], [1000.0])
        s.setReal([vr["plate.front_left.velocity_m_s"]], [5.0e5])
        for k in range(50):
            s.doStep(currentCommunicationPoint=k * 0.002, communicationStepSize=0.002)

    case("divergence", diverges)

    def missing_resource(m):
        broken = tempfile.mkdtemp()
        shutil.copytree(unzipped, broken, dirs_exist_ok=True)
        import os
        os.remove(os.path.join(broken, "resources", "truck.urdf"))
        s = FMU2Slave(guid=md.guid, unzipDirectory=broken,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="r")
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE

        def logger(env, instance, status, category, message):
            m.append(message.decode())

        s._keep_logger = fmi2CallbackLoggerTYPE(logger)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = s._keep_logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, size: None)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        s.instantiate(callbacks=callbacks, loggingOn=True)

    case("missing_resource", missing_resource)

    def stop_before_start(m):
        s = fresh(m, "s")
        s.setupExperiment(startTime=1.0, stopTime=0.5)

    case("stop_before_start", stop_before_start)

    def huge_step(m):
        initialised(m, "h").doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0e9)

    case("huge_step", huge_step)

    def past_stop(m):
        s = fresh(m, "p")
        s.setupExperiment(startTime=0.0, stopTime=0.01)
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)

    case("past_stop", past_stop)

    def small_time_step(m):
        s = fresh(m, "t")
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["time_step_s"]], [1.0e-9])
        s.exitInitializationMode()

    case("small_time_step", small_time_step)

    def beyond_stroke(m):
        s = initialised(m, "b")
        # 1 m of command, where the rig's stroke is +-0.125 m: warnings through the logger
        # before the step (a run warns of both).
        s.setReal([vr["plate.front_left.displacement_m"]], [1.0])
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)

    case("beyond_stroke", beyond_stroke)
    print(json.dumps(report))


if __name__ == "__main__":
    cmd, fmu = sys.argv[1], sys.argv[2]
    if cmd == "validate":
        print(json.dumps(list(validate_fmu(fmu))))
    elif cmd == "inputs":
        md = read_model_description(fmu)
        print(json.dumps([v.name for v in md.modelVariables if v.causality == "input"]))
    elif cmd == "simulate":
        simulate(fmu, sys.argv[3], sys.argv[4], float(sys.argv[5]), sys.argv[6:])
    elif cmd == "plain":
        plain(fmu, sys.argv[3], sys.argv[4], float(sys.argv[5]), sys.argv[6:])
    elif cmd == "rollback":
        rollback(fmu, sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]))
    elif cmd == "two":
        two(fmu, sys.argv[3], float(sys.argv[4]), sys.argv[5], sys.argv[6], sys.argv[7])
    elif cmd == "bad":
        bad(fmu)
    elif cmd == "cross":
        cross(fmu, sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), sys.argv[7])
    elif cmd == "leak":
        leak(fmu, sys.argv[3], float(sys.argv[4]))
    else:
        sys.exit(f"unknown command {cmd}")
