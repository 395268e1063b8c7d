#!/usr/bin/env python3
"""Scaling projection of one sample over MPI ranks (docs/distributed.md, "Projection to 16–512 ranks"):
the replicated version as built and the halo decomposition as designed, from a cost
model calibrated on measured per-step costs.

    python3 validation/mpi_projection.py --t1 1.0e-7 --pair-fraction 0.6 \
        --integration-fraction 0.26 --beta 5e9 --latency 5e-6 [--imbalance 0.2] \
        [--loads-per-halo-sphere 2.8] [--bytes-per-pair 48]

--t1: one process's wall time per particle-step (s) at a large sample (from `sscc
bench`); --pair-fraction f: the share of the contact stage in a step;
--integration-fraction g: the share of the integration; --beta: bytes/s of the
exchange per rank (validation/mpi_pingpong.c measures it); --latency: seconds per
message (or per collective stage); --imbalance u: the ranks' waiting for the slowest,
as a fraction of their share of the step (measured: the exchange's time beyond its
bytes/β); --loads-per-halo-sphere c: pair loads that travel per halo sphere.
Replicated, as built (every rank holds the sample, evaluates 1/P of the pairs and
advances 1/P of the spheres; each step it receives the halo of the other ranks' spheres
its pairs read, 72 B each, and the loads of the pairs that cross to its spheres, c per
halo sphere at 48 B, in P − 1 send-receive rounds each, plus one all-gather of the chunk
sums; a share 1 − f − g of the step, the rest, runs on every rank on the whole sample):

    t(P) = N·t1·((f + g)·(1 + u)/P + 1 − f − g) + (72 + 48·c)·(h/2)·(N/P)/β
           + L·(2·(P − 1) + 2·⌈log2 P⌉)

Halo (spheres partitioned, 72 B per halo sphere per step to ≤ 26 neighbours, one
all-reduce of the servo sums):

    t(P) = (N/P)·t1·(1 + f·h/2)·(1 + u) + 72·h·(N/P)/β + 26·L + L·⌈log2 P⌉

with h(P) the halo fraction of a cube of N/P spheres (0.838 mm³ each, halo width
1.35 mm, × 1.2 for Morton blocks; each pair evaluated once, by the rank of its i, reads
about half of it, h/2) and u the load imbalance: the time the ranks wait for the slowest
at the exchanges, as a fraction of their share of the step. Efficiency = N·t1 / (P·t(P)).
"""
import argparse
import math


def halo_fraction(n, p, volume=0.838, width=1.35, shape=1.2):
    side = (n / p * volume) ** (1 / 3)
    return shape * (((side + 2 * width) / side) ** 3 - 1)


def replicated(n, p, a):
    split = a.pair_fraction + a.integration_fraction
    t = n * a.t1 * (split * (1 + a.imbalance) / p + 1 - split)
    halo_spheres = min(1.0, halo_fraction(n, p) / 2) * n / p
    t += (72 + a.bytes_per_pair * a.loads_per_halo_sphere) * halo_spheres / a.beta
    return t + a.latency * (2 * (p - 1) + 2 * math.ceil(math.log2(p)))


def halo(n, p, a):
    h = halo_fraction(n, p)
    t = n / p * a.t1 * (1 + a.pair_fraction * h / 2) * (1 + a.imbalance)
    t += 72 * h * n / p / a.beta
    return t + 26 * a.latency + a.latency * math.ceil(math.log2(p))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t1", type=float, required=True)
    ap.add_argument("--pair-fraction", type=float, default=0.6)
    ap.add_argument("--integration-fraction", type=float, default=0.26)
    ap.add_argument("--beta", type=float, required=True)
    ap.add_argument("--latency", type=float, required=True)
    ap.add_argument("--bytes-per-pair", type=float, default=48.0)
    ap.add_argument("--loads-per-halo-sphere", type=float, default=2.8)
    ap.add_argument("--imbalance", type=float, default=0.0)
    a = ap.parse_args()
    ranks = [2, 16, 64, 256, 512]
    print("| spheres | model | " + " | ".join(f"P = {p}" for p in ranks) + " |")
    print("|---|---|" + "---|" * len(ranks))
    for n in (1e6, 1e7):
        for name, model in (("replicated", replicated), ("halo", halo)):
            cells = []
            for p in ranks:
                t = model(n, p, a)
                cells.append(f"{n * a.t1 / (p * t):.2f}")
            print(f"| {n:.0e} | {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
