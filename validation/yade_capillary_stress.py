# Capillary state of Yade's Law2_ScGeom_CapillaryPhys_Capillarity on a packing, after one
# step at a suction, for comparison with sscc on the same packing (frozen geometry,
# bridges at contact only, Yade's binary fusion rule):
#
#   sscc capillary-files --out capfiles
#   (cd capfiles && yade -j1 -n -x ../validation/yade_capillary_stress.py ../dense.txt 10e3)
#   sscc run validation/yade-compare.toml --out yade-compare     # same packing and suction
#
# Prints one JSON line: bridges per particle, mean fusion number, suction stress
# tr(σ^cap)/3 = (1/3V) Σ |F_cap|·|l| over menisci (kPa), and the total meniscus volume.
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
from yade_common import load_periodic  # noqa: E402

packing, suction = sys.argv[1], float(sys.argv[2])
n = load_periodic(packing)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_CapillaryPhys()],
        [Law2_ScGeom_FrictPhys_CundallStrack()],
    ),
    Law2_ScGeom_CapillaryPhys_Capillarity(capillaryPressure=suction, fusionDetection=True, binaryFusion=True),
    NewtonIntegrator(damping=0.2),
]
O.dt = 1e-12  # one step that moves nothing measurable
O.run(1, True)
menisci = [i for i in O.interactions if i.isReal and i.phys.meniscus]
trace, volume, fusion = 0.0, 0.0, 0
for i in menisci:
    a, b = O.bodies[i.id1].state.pos, O.bodies[i.id2].state.pos
    l = b - a + O.cell.hSize * i.cellDist
    trace += i.phys.fCap.norm() * l.norm()
    volume += i.phys.vMeniscus
    fusion += i.phys.fusionNumber
print(json.dumps({
    "code": "yade " + version,
    "suction_kpa": suction / 1e3,
    "particles": n,
    "bridges_per_particle": 2.0 * len(menisci) / n,
    "mean_fusion_number": fusion / max(len(menisci), 1),
    "suction_stress_kpa": trace / (3.0 * O.cell.volume) / 1e3,
    "bridge_volume_mm3": volume * 1e9,
}))
