#!/usr/bin/python3
"""Compare single liquid bridges of `sscc bridge` with Yade's own Young-Laplace solver
(J. Duriez's solveLiqBridge.py from Yade's examples/capillaryLaplaceYoung, a finite-
difference integration of the profile).

    /usr/bin/python3 validation/yade_bridge_compare.py [path/to/sscc]

For each (r, u*, delta1) Yade gives the gap, volume, force and delta2; sscc is asked for
the stable bridge at that gap and the two are compared. Prints a table and the largest
relative differences. Needs python3-scipy and Yade's examples (Debian package yade).
"""
import json
import subprocess
import sys
from math import cos, pi, sin, sqrt, tan  # solveLiqBridge expects these names

import numpy

sys.path.insert(0, "/usr/share/doc/yade/examples/capillaryLaplaceYoung")
import solveLiqBridge as yade_lb  # noqa: E402

for name in ("sin", "cos", "tan", "sqrt", "pi"):
    setattr(yade_lb, name, globals()[name])
yade_lb.numpy = numpy
yade_lb.radians = numpy.radians
yade_lb.degrees = numpy.degrees

sscc = sys.argv[1] if len(sys.argv) > 1 else "target/release/sscc"
cases = [(1, 1, 40), (1, 10, 20), (1, 100, 7), (2, 10, 30), (2, 1, 50), (1.5, 5, 25)]
worst = {"force": 0.0, "volume": 0.0, "delta2": 0.0}
print(f"{'r':>4} {'u*':>6} {'d1':>5} {'D*':>9} {'F* yade':>10} {'F* sscc':>10} {'V* yade':>11} {'V* sscc':>11} {'d2 yade':>8} {'d2 sscc':>8}")
for r, u, d1 in cases:
    out = yade_lb.solveLiqBridge(r, 0, u, d1, 1e-5, False, False, False)
    dist, vol, force, _, d2 = out[0], out[1], out[2], out[3], out[4]
    js = json.loads(subprocess.check_output([
        sscc, "bridge", "--radius-ratio", str(r), "--contact-angle", "0",
        "--suction-star", str(u), "--gap-star", repr(max(dist, 0.0)), "--json"]))
    print(f"{r:>4} {u:>6} {d1:>5} {dist:>9.5f} {force:>10.5f} {js['force_star']:>10.5f} "
          f"{vol:>11.4e} {js['volume_star']:>11.4e} {d2:>8.3f} {js['delta2_deg']:>8.3f}")
    worst["force"] = max(worst["force"], abs(js["force_star"] / force - 1))
    worst["volume"] = max(worst["volume"], abs(js["volume_star"] / vol - 1))
    worst["delta2"] = max(worst["delta2"], abs(js["delta2_deg"] - d2))
print("largest relative difference: force {force:.2e}, volume {volume:.2e}; delta2 {delta2:.3f} deg".format(**worst))
