#!/usr/bin/env python3
"""The batched step from Python against the same C++ loop, side by side.

Both step the same scene (a parallel bond per contact, sheared and spun: the
scene of the module's _time_step_batch_cpp) `steps` times; Python calls
ContactLaw.step_batch on its numpy columns, C++ calls bondlaw::step_batch on
ContactArrays. Prints ns per contact-step of each and their ratio.

    PYTHONPATH=build/python python3 python/tools/bench_step_batch.py [--contacts 1000000] [--steps 20] [--repeat 3]
"""

import argparse
import time

import numpy as np

import bondlaw

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--contacts", type=int, default=1000000)
parser.add_argument("--steps", type=int, default=20)
parser.add_argument("--repeat", type=int, default=3, help="best of this many timings each")
parser.add_argument("--dtype", default="float64", choices=["float64", "float32"])
o = parser.parse_args()
dtype = np.dtype(o.dtype)

law = bondlaw.ContactLaw(dtype=dtype)
R = 1e-4
n = o.contacts
contacts = bondlaw.Contacts(n, dtype)
bond = law.make_bond(R, R, 0.29 * 2 * R, 0.0)
contacts.set(slice(None), law.form_bond(bondlaw.State(dtype), bond, 0.0), bond)
k = bondlaw.KinematicsColumns(n, dt=1e-8, dtype=dtype)
k.normal[2] = 1
k.overlap[:] = 1e-9 * (np.arange(n) % 7)
k.contact_velocity[:] = np.array([1e-4, -2e-4, 1e-5])[:, None]
k.relative_angular_velocity[:] = np.array([0.1, -0.2, 0.05])[:, None]
k.radius1[:] = k.radius2[:] = R
loads = bondlaw.LoadColumns(n, dtype)


def python_loop():
    start = time.perf_counter()
    for _ in range(o.steps):
        law.step_batch(contacts, k, loads)
    return time.perf_counter() - start


python_seconds, cpp_seconds = [], []
for _ in range(o.repeat):  # interleaved: both see the same machine state
    python_seconds.append(python_loop())
    cpp_seconds.append(law._time_step_batch_cpp(n, o.steps))
per = 1e9 / (n * o.steps)
p, c = min(python_seconds) * per, min(cpp_seconds) * per
print(f"{n} contacts x {o.steps} steps, {o.dtype}: Python step_batch {p:.2f} ns, C++ step_batch {c:.2f} ns "
      f"per contact-step; ratio {p / c:.3f}")
