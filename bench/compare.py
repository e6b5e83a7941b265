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
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["real_time"] * scale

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

# one table of the figures (README "Speed"), when run.sh passes the learner benchmarks and
# the machine's description: Apprentice beside the baseline of the same run, and their ratio
if len(sys.argv) > 4:
    learners = {b["run_name"].split("/")[0].replace("BM_", ""): b for b in json.load(open(sys.argv[3]))["benchmarks"]
                if b.get("run_type", "iteration") == "iteration" and "error_occurred" not in b}
    print()
    print("Summary (" + "; ".join(line.strip() for line in open(sys.argv[4]) if line.strip()) + ")")
    table = []
    def row(work, ours, base, note=""):
        fmt = lambda t: "-" if t is None else (f"{t / 1e3:.2f} s" if t >= 1e3 else f"{t:.3g} ms")
        ratio = f"{base / ours:.1f}x" if (ours and base) else "-"
        table.append((work, fmt(ours), fmt(base), ratio, note))
    r128, vi = rows.get(128, {}), ref_vi.get(128)
    base_vi = vi["t_vi"] * 1e3 if vi else None
    for name, label in (("ValueIterationJacobi", "1 thread"), ("ValueIterationJacobi2Threads", "2 threads")):
        if name in r128:
            row(f"value iteration 128^2, gamma 0.99, residual 1e-6 ({label})", ms(r128[name]), base_vi, "ref: value iteration")
    if "PolicyIterationSparseLU" in r128:
        row("policy iteration (sparse LU), 128^2, same stopping rule", ms(r128["PolicyIterationSparseLU"]), base_vi,
            "ref: value iteration")
    soft = ref_soft.get(128)
    base_sweep = soft["t_backward"] / soft["sweeps_mean"] * 1e3 if soft else None
    for name, label in (("SoftValueIteration", "1 thread"), ("SoftValueIteration2Threads", "2 threads")):
        if name in r128:
            row(f"soft value iteration per sweep, 128^2 ({label})", ms(r128[name]) / r128[name]["sweeps"], base_sweep)
    ref_iter = learners.get("RefIrlPy_MaxEntIteration128")
    for name, label in (("MaxEntIteration128_Cold", "cold"), ("MaxEntIteration128_Warm", "warm")):
        if name in learners:
            row(f"one MaxEnt iteration, 128^2 ({label})", ms(learners[name]), ms(ref_iter) if ref_iter else None)
    if "Projection128_Run30" in learners:
        row("30-iteration projection run, Abbeel & Ng 128^2", ms(learners["Projection128_Run30"]), None, "no baseline here")
    if "Projection512_FirstIteration" in learners:
        row("first projection iteration, 512^2", ms(learners["Projection512_FirstIteration"]), None, "no baseline here")
    widths = [max(len(str(r[i])) for r in table + [("work", "Apprentice", "baseline", "ratio", "note")]) for i in range(5)]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(("work", "Apprentice", "baseline", "ratio", "note"), widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in table:
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |")
