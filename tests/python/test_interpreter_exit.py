"""The interpreter exits cleanly while another thread is inside a qpath call. It aborted
("terminate called without an active exception", exit 134) or crashed in 3 to 9 of 20 exits
with a daemon thread in simulate or sweep: the thread, ended by CPython as it took the GIL back
during finalization, was unwound through a joinable std::thread and pybind11's noexcept
gil_scoped_release. Each case runs in a fresh interpreter, many times, in bounded time."""
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

SHORT = ("commands:\n  - straight: {length_m: 15}\n  - turn: {angle_deg: 90, radius_m: 8}\n"
         "  - straight: {length_m: 15}\n")

# A daemon thread in a long call when the main thread ends (or is interrupted, then ends).
CHILD = f"""
import os, signal, sys, threading, time
import qpath
p = qpath.compile_script({SHORT!r})
v = qpath.Vehicle()
calls = {{
    "simulate": lambda: qpath.simulate(p, v, duration_s=30000.0, log_rate_hz=1.0),
    "sweep": lambda: qpath.sweep(p, ["speed=5:9:0.1", "seed=1:50"], v,
                                 turbulence_sigma_mps=0.2, threads=2),
    "trajectory": lambda: qpath.trajectory(p, v, speed_mps=0.05, rate_hz=1000.0),
}}
which, shape = sys.argv[1], sys.argv[2]
inside = threading.Event()
def run():
    inside.set()
    calls[which]()
worker = threading.Thread(target=run, daemon=True)
worker.start()
inside.wait()
if shape == "exit":
    time.sleep(0.2)
else:  # Ctrl-C to the main thread while it waits for the worker
    threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    try:
        while worker.is_alive():
            time.sleep(0.02)
    except KeyboardInterrupt:
        pass
print("main done", flush=True)
"""


def _exit_once(which, shape):
    start = time.monotonic()
    r = subprocess.run([sys.executable, "-c", CHILD, which, shape], capture_output=True,
                       text=True, timeout=60, env=os.environ)
    return r.returncode, r.stdout, r.stderr, time.monotonic() - start


@pytest.mark.parametrize("which, shape, runs", [("simulate", "exit", 16), ("sweep", "exit", 16),
                                                ("simulate", "interrupt", 10),
                                                ("trajectory", "exit", 4)])
def test_the_interpreter_exits_cleanly_with_a_thread_inside_a_call(which, shape, runs):
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda _: _exit_once(which, shape), range(runs)))
    for rc, out, err, seconds in results:
        assert rc == 0 and "terminate called" not in err, (rc, err[-400:])
        assert out.strip() == "main done"
        assert seconds < 30.0  # (the exit stops simulate and sweep; it waits at most 5 s)
