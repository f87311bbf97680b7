#!/usr/bin/env python3
"""Compile, check, fly and plot the race track from Python, as a notebook would (each block is a
cell). Run: PYTHONPATH=build/lib/python python3 share/python/fly_race_track.py [OUT_DIR]
(installed: the module is in PREFIX/lib/python3/dist-packages, this script in
PREFIX/share/qpath/python). Writes OUT_DIR/race_track_python.png (default: the current folder).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt
import numpy as np

import qpath

here = os.path.dirname(os.path.abspath(__file__))
share = os.path.dirname(here)
# The example paths: beside the installed share/qpath, or the checkout's paths/.
script = next(p for p in (os.path.join(share, "paths", "race_track.yaml"),
                          os.path.join(share, "..", "paths", "race_track.yaml"))
              if os.path.exists(p))
out_dir = sys.argv[1] if len(sys.argv) > 1 else "."

# 1. Compile the path and load the vehicle.
path = qpath.compile_script(script)
vehicle = qpath.load_vehicle()
print(f"{path.name}: {path.length_m:.1f} m, {len(path)} samples")

# 2. Where is it flyable? The design velocity, and a check above it.
vmax = qpath.vmax(path, vehicle)
print(f"v_max = {vmax['v_max_mps']:.3f} m/s, feasible speeds {vmax['intervals']}")
check = qpath.check(path, vehicle, speed_mps=12.0)
print(check["report"].splitlines()[0])

# 3. Fly it at 12 m/s, more than the thrust allows, with and without PCH.
with_pch, log = qpath.simulate(path, vehicle, speed_mps=12.0)
without, log_off = qpath.simulate(path, vehicle, speed_mps=12.0, pch=False)
print(f"max cross-track: {with_pch['max_cross_track_m']:.3f} m with PCH, "
      f"{without['max_cross_track_m']:.3f} m without")

# 4. Plot: the track from above, the cross-track error and the thrust against time.
s = path.samples
fig, (top, cross, thrust) = plt.subplots(3, 1, figsize=(8, 11))
top.plot(s["y_m"], s["x_m"], "k--", lw=1, label="path")
top.plot(log["y_m"], log["x_m"], label="PCH")
top.plot(log_off["y_m"], log_off["x_m"], label="no PCH")
top.set(xlabel="east [m]", ylabel="north [m]", title="race track at 12 m/s, from above")
top.set_aspect("equal")
top.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0))  # beside the track, not on it
cross.plot(log["t_s"], log["cross_track_m"], label="PCH")
cross.plot(log_off["t_s"], log_off["cross_track_m"], label="no PCH")
cross.set(xlabel="t [s]", ylabel="cross-track [m]")
cross.legend()
thrust.plot(log["t_s"], log["delta_T"], label="delta_T (PCH)")
thrust.axhline(vehicle.delta_T_max, color="r", lw=0.8, label="delta_T_max")
thrust.set(xlabel="t [s]", ylabel="normalized thrust [-]")
thrust.legend()
fig.tight_layout()
out = os.path.join(out_dir, "race_track_python.png")
fig.savefig(out, dpi=100)
print(f"wrote {out}")
assert np.isfinite(log["cross_track_m"]).all()
