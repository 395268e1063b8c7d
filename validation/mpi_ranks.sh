#!/bin/bash
# One sample over MPI ranks against threads and LIGGGHTS, in the same minutes
# (docs/distributed.md, "Measured"): `sscc bench` on 1 and 2 threads of the default
# build, on 1 and 2 ranks (one thread each) and 2 ranks × 2 threads (unbound) of the `mpi`
# build, and LIGGGHTS on 1 and 2 ranks, at 10k and 80k spheres, dry and wet (10 kPa,
# sscc only), with the exchange's bytes, messages and seconds per step, the halo
# spheres and pair loads each rank receives per step, and the peak
# resident memory of rank 0 and of the largest rank.
#
#   validation/mpi_ranks.sh SSCC_BIN SSCC_MPI_BIN PACKDIR OUT.jsonl [ROUNDS]
#
# PACKDIR holds dense.txt (`sscc pack --particles 10000 --diameter-range 0.8,1.2mm
# --stress 100kPa --seed 1`), dense80k.txt (validation/tile_packing.py with 2 tiles
# per edge) and their LAMMPS twins dense.data, dense80k.data
# (validation/packing_to_lammps_data.py). Wall-clock rates: run it on a quiet machine.
set -u
BIN=$1 MPIBIN=$2 DIR=$3 OUT=$4 ROUNDS=${5:-1}
HERE=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
declare -A STEM=([10k]=dense [80k]=dense80k)
declare -A STEPS=([10k]=1000 [80k]=150)
MPIRUN=(mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1)
load() { cut -d' ' -f1 /proc/loadavg; }

sscc_run() { # label size wet threads launcher...
    local label=$1 size=$2 wet=$3 th=$4
    shift 4
    local extra=()
    [ "$wet" = 1 ] && extra=(--suction 10kPa)
    "$@" bench --packing "$DIR/${STEM[$size]}.txt" --steps "${STEPS[$size]}" --repeat 2 \
        --warmup 3 --threads "$th" "${extra[@]}" --json >"$TMP/bench.json" 2>"$TMP/err" ||
        { cat "$TMP/err"; return; }
    python3 - "$label" "$size" "$wet" "$th" "$(load)" "$TMP/bench.json" >>"$OUT" <<'PY'
import json, sys
label, size, wet, th, load, bench = sys.argv[1:]
d = json.load(open(bench))
x = d.get("exchange", {})
print(json.dumps({
    "code": label, "size": size, "wet": wet == "1", "threads": d.get("threads", int(th)), "load": float(load),
    "rate": d["particle_steps_per_second"], "ranks": d.get("ranks", 1),
    "exchange_bytes_per_step": x.get("bytes_per_step"), "exchanges_per_step": x.get("messages_per_step"),
    "halo_spheres_per_step": x.get("halo_spheres_per_step"),
    "loads_received_per_step": x.get("loads_received_per_step"),
    "exchange_ms_per_step": 1e3 * x.get("seconds", 0) / d["steps"],
    **{f"exchange_{k}_ms_per_step": 1e3 * x.get(f"{k}_seconds", 0) / d["steps"]
       for k in ("encode", "gather", "decode")},
    "step_ms": 1e3 * d["wall_seconds"] / d["steps"],
    "rss_rank0_b_per_sphere": (d["resident_peak_bytes"] or 0) / d["particles"],
    "rss_max_rank_b_per_sphere": max(d.get("resident_peak_bytes_ranks") or [0]) / d["particles"],
    "pairs_per_particle": d["pairs_per_particle"],
}))
PY
    tail -1 "$OUT"
}

liggghts_run() { # size ranks
    local size=$1 np=$2 data="$DIR/${STEM[$1]}.data"
    [ -f "$data" ] || return 0
    "${MPIRUN[@]}" -np "$np" liggghts -in "$HERE/liggghts_dry_bench.in" -var data "$data" \
        -var steps "${STEPS[$size]}" -var warm 10 -var dt 1.264e-6 -log "$TMP/lig.log" \
        -echo none -screen none >/dev/null 2>&1
    python3 - "$size" "$np" "$(load)" "$TMP/lig.log" "$data" "${STEPS[$size]}" >>"$OUT" <<'PY'
import json, re, sys
size, np, load, log, data, steps = sys.argv[1:]
loops = re.findall(r"Loop time of ([0-9.eE+-]+) on", open(log).read())
with open(data) as f:
    atoms = next(int(l.split()[0]) for l in f if l.strip().endswith("atoms"))
print(json.dumps({"code": "liggghts", "size": size, "wet": False, "threads": 1,
                  "ranks": int(np), "load": float(load), "rate": atoms * int(steps) / float(loops[-1])}))
PY
    tail -1 "$OUT"
}

echo "start $(date -u +%FT%TZ) $(uptime)"
for round in $(seq "$ROUNDS"); do
    for size in 10k 80k; do
        for wet in 0 1; do
            sscc_run threads "$size" "$wet" 1 "$BIN"
            sscc_run threads "$size" "$wet" 2 "$BIN"
            sscc_run ranks "$size" "$wet" 1 "${MPIRUN[@]}" -n 1 "$MPIBIN"
            sscc_run ranks "$size" "$wet" 1 "${MPIRUN[@]}" -n 2 "$MPIBIN"
            # mpirun binds each rank to one core by default: unbound, each may run two.
            sscc_run ranks "$size" "$wet" 2 "${MPIRUN[@]}" --bind-to none -n 2 "$MPIBIN"
        done
        liggghts_run "$size" 1
        liggghts_run "$size" 2
    done
done
echo "end $(date -u +%FT%TZ) $(uptime)"
python3 - "$OUT" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
keys = sorted({(r["size"], r["wet"], r["code"], r["ranks"], r["threads"]) for r in rows})
print("size wet code ranks×threads  rate (1e6 particle-steps/s)  exchange (kB/step, ms/step)  halo")
for k in keys:
    sel = [r for r in rows if (r["size"], r["wet"], r["code"], r["ranks"], r["threads"]) == k]
    rate = statistics.median(r["rate"] for r in sel) / 1e6
    xb = [r.get("exchange_bytes_per_step") for r in sel if r.get("exchange_bytes_per_step")]
    xm = [r.get("exchange_ms_per_step") for r in sel if r.get("exchange_ms_per_step")]
    halo = [r.get("halo_spheres_per_step") for r in sel if r.get("halo_spheres_per_step")]
    x = f"{statistics.median(xb) / 1e3:8.1f} {statistics.median(xm):6.3f}" if xb else ""
    x += f"  halo {statistics.median(halo):8.0f} spheres/step" if halo else ""
    print(f"{k[0]:>4} {'wet' if k[1] else 'dry'} {k[2]:>8} {k[3]}×{k[4]}  {rate:7.2f}  {x}")
PY
