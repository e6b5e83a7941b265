#!/usr/bin/env python3
"""Prints the solver benchmark table: Apprentice medians beside ref_irl.py on the same world."""
import json
import sys

ours = json.load(open(sys.argv[1]))
ref = [json.loads(line) for line in open(sys.argv[2]) if line.strip()]
ref_vi = {r["n"]: r for r in ref if r["algo"] == "vi"}
ref_soft = {r["n"]: r for r in ref if r["algo"] == "maxent"}

rows = {}
for b in ours["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name, n = b["run_name"].split("/")[:2]
    rows.setdefault(int(n), {})[name.replace("BM_", "")] = b

def ms(b):
    return b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6

print("Value iteration, GW-slip world (4 actions, slip 0.3, gamma 0.99, residual 1e-6, V0 = 0)")
print(f"{'N^2':>6} {'sweeps':>6} {'ref_irl.py':>11} {'Jacobi 1T':>10} {'x':>5} {'Jacobi 2T':>10} {'x':>5}"
      f" {'Gauss-Seidel':>12} {'sweeps':>6}")
for n in sorted(rows):
    r = rows[n]
    j1, j2, gs = r.get("ValueIterationJacobi"), r.get("ValueIterationJacobi2Threads"), r.get("ValueIterationGaussSeidel")
    base = ref_vi.get(n, {}).get("t_vi")
    base_ms = f"{base * 1e3:9.1f}ms" if base else "        n/a"
    ratio = lambda b: f"{base * 1e3 / ms(b):5.1f}" if (base and b) else "  n/a"
    print(f"{n:>4}^2 {int(j1['sweeps']) if j1 else 0:>6} {base_ms:>11} {ms(j1):8.1f}ms {ratio(j1)} "
          f"{ms(j2):8.1f}ms {ratio(j2)} {ms(gs):10.1f}ms {int(gs['sweeps']):>6}")

print()
print("Soft value iteration, time per sweep (ref: one MaxEnt backward pass on its own reward;"
      " ours: the corner reward above)")
print(f"{'N^2':>6} {'ref ms/sweep':>13} {'1 thread':>9} {'x':>5} {'2 threads':>10} {'x':>5}")
for n in sorted(rows):
    one, two = rows[n].get("SoftValueIteration"), rows[n].get("SoftValueIteration2Threads")
    if not one:
        continue
    r = ref_soft.get(n)
    ref_sweep = r["t_backward"] / r["sweeps_mean"] * 1e3 if r else float("nan")
    per = lambda b: ms(b) / b["sweeps"] if b else float("nan")
    print(f"{n:>4}^2 {ref_sweep:13.4f} {per(one):9.4f} {ref_sweep / per(one):5.1f} "
          f"{per(two):10.4f} {ref_sweep / per(two):5.1f}")
