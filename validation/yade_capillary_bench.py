# Side-by-side capillary throughput: Yade's Law2_ScGeom_CapillaryPhys_Capillarity on the
# same periodic packing and the same capillary files (written by `sscc capillary-files`).
#
#   sscc pack --particles 10000 --diameter-range 0.045mm,0.055mm --stress 100kPa --seed 1 --out dense.txt
#   sscc capillary-files --out capfiles
#   (cd capfiles && yade -j1 -n -x ../validation/yade_capillary_bench.py ../dense.txt 2000 10e3)
#   sscc bench --packing dense.txt --suction 10kPa --threads 1 --steps 2000
#
# Yade reads the files M(r=1) ... M(r=10) from its working directory. The contact law is
# the paper's (Yade's FrictMat: k_n = 2E·R1R2/(R1+R2), k_s = poisson·k_n), local damping
# 0.2, fusion detection on (Yade's binary rule). Prints one JSON line.
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from yade_common import load_periodic, timed_run  # noqa: E402

packing, steps, suction = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
n = load_periodic(packing)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.1)]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.1)],
        [Ip2_FrictMat_FrictMat_CapillaryPhys()],
        [Law2_ScGeom_FrictPhys_CundallStrack()],
    ),
    Law2_ScGeom_CapillaryPhys_Capillarity(capillaryPressure=suction, fusionDetection=True, binaryFusion=True),
    NewtonIntegrator(damping=0.2),
]
wall = timed_run(steps)
bridges = sum(1 for i in O.interactions if i.isReal and i.phys.meniscus)
print(json.dumps({
    "code": "yade " + version,
    "particles": n,
    "steps": steps,
    "threads": O.numThreads,
    "wall_seconds": wall,
    "particle_steps_per_second": n * steps / wall,
    "bridges_per_particle": 2.0 * bridges / n,
}))
