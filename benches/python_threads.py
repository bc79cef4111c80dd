"""Benchmark (not a test): two 3D runs on two Python threads against one, with the
package installed (`pip install ./python`). The GIL is released during a run, so on two
cores two runs take about as long as one.

    python3 benches/python_threads.py
"""
import json
import os
import threading
import time

import truckride

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
scene = os.path.join(root, "scenes/full-truck/iso8608-class-c-60kmh.toml")


def one():
    truckride.run(scene, model="multibody")


one()  # warm up
t0 = time.perf_counter()
one()
single = time.perf_counter() - t0
threads = [threading.Thread(target=one) for _ in range(2)]
t0 = time.perf_counter()
for t in threads:
    t.start()
for t in threads:
    t.join()
double = time.perf_counter() - t0
print(json.dumps({"one_run_s": single, "two_runs_on_two_threads_s": double, "ratio": double / single}, indent=2))
