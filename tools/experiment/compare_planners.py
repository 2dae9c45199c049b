"""Runs `safeplan plan` for several planners and seeds on one scenario and summarises the
weighted clearance, the awareness deviation and the first-solution time (medians), with the
targets of the planner issue. Results go to a temporary folder first and replace
results/experiment/ only when every run has finished, so a finished experiment is never
mixed with a partial one."""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

PLANNERS = ["birrtstar", "rrtstar", "rrtstar-clearance", "bitrrt-clearance", "rrtconnect"]


def median(values):
    return statistics.median(values) if values else None


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--cli", required=True)
    p.add_argument("--scenario", default="scenarios/balloons.yaml")
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--time", type=float, default=1.0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default="results/experiment")
    a = p.parse_args()

    parent = os.path.dirname(os.path.abspath(a.out)) or "."
    os.makedirs(parent, exist_ok=True)
    work = tempfile.mkdtemp(prefix=".experiment-", dir=parent)
    runs = {name: [] for name in PLANNERS}
    for name in PLANNERS:
        for seed in range(1, a.seeds + 1):
            plan = os.path.join(work, f"{name}-seed{seed}.json")
            cmd = [a.cli, "plan", a.scenario, "--planner", name, "--time", str(a.time), "--threads", str(a.threads),
                   "--seed", str(seed), "--out", plan]
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            if r.returncode not in (0, 3):
                shutil.rmtree(work)
                sys.exit(f"run-experiment: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
            j = json.load(open(plan))
            runs[name].append({
                "seed": seed,
                "solved": j["solved"],
                "first_solution_time": j["first_solution_time"],
                "weighted_clearance": j["cost"]["weighted_clearance"] if j["solved"] else None,
                "awareness": j["cost"]["awareness"] if j["solved"] else None,
                "path_length": j["path_length"],
            })
            print(f"{name:>18} seed {seed:2d}: " + (
                f"weighted clearance {runs[name][-1]['weighted_clearance']:.4f} m, awareness "
                f"{runs[name][-1]['awareness']:.3f} rad, first solution {j['first_solution_time']:.4f} s"
                if j["solved"] else "no solution"), flush=True)

    summary = {"scenario": a.scenario, "time": a.time, "threads": a.threads, "seeds": a.seeds, "planners": {}}
    for name, rs in runs.items():
        ok = [r for r in rs if r["solved"]]
        summary["planners"][name] = {
            "solved": len(ok),
            "median_weighted_clearance": median([r["weighted_clearance"] for r in ok]),
            "median_awareness": median([r["awareness"] for r in ok]),
            "median_first_solution_time": median([r["first_solution_time"] for r in ok]),
            "runs": rs,
        }
    s = summary["planners"]
    b = s["birrtstar"]

    def ratio(x, y):
        return x / y if x is not None and y not in (None, 0) else None
    targets = {
        "clearance_vs_rrtstar": ratio(b["median_weighted_clearance"], s["rrtstar"]["median_weighted_clearance"]),
        "clearance_vs_rrtstar_clearance": ratio(b["median_weighted_clearance"],
                                                s["rrtstar-clearance"]["median_weighted_clearance"]),
        "first_solution_vs_rrtconnect": ratio(b["median_first_solution_time"],
                                              s["rrtconnect"]["median_first_solution_time"]),
    }
    targets["met"] = {
        "weighted clearance >= 1.3x rrtstar's": (targets["clearance_vs_rrtstar"] or 0) >= 1.3,
        "weighted clearance >= rrtstar-clearance's": (targets["clearance_vs_rrtstar_clearance"] or 0) >= 1.0,
        "first-solution time <= 2x rrtconnect's": (targets["first_solution_vs_rrtconnect"] or 1e9) <= 2.0,
    }
    summary["targets"] = targets
    with open(os.path.join(work, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)

    try:
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(13, 4))
        for ax, key, label in zip(axes, ["weighted_clearance", "awareness", "first_solution_time"],
                                  ["weighted clearance [m] (higher is safer)", "awareness deviation [rad]",
                                   "first-solution time [s]"]):
            data = [[r[key] for r in runs[n] if r["solved"]] or [float("nan")] for n in PLANNERS]
            ax.boxplot(data, labels=PLANNERS)
            ax.set_title(label, fontsize=10)
            ax.tick_params(axis="x", labelrotation=30, labelsize=8)
        fig.suptitle(f"{a.scenario}: {a.seeds} seeds, {a.time} s, {a.threads} threads (birrtstar)")
        fig.tight_layout()
        fig.savefig(os.path.join(work, "comparison.png"), dpi=100)
    except ImportError:
        print("run-experiment: matplotlib missing, no plot", file=sys.stderr)

    if os.path.exists(a.out):
        shutil.rmtree(a.out)
    os.rename(work, a.out)

    print(f"\n{a.scenario}, {a.seeds} seeds, {a.time} s, birrtstar on {a.threads} threads (OMPL planners: 1)")
    print(f"{'planner':>18} {'solved':>7} {'w. clearance':>13} {'awareness':>10} {'first sol.':>11}")
    fmt = lambda v, f: format(v, f) if v is not None else "-"
    for name in PLANNERS:
        x = s[name]
        print(f"{name:>18} {x['solved']:>4}/{a.seeds:<2} {fmt(x['median_weighted_clearance'], '13.4f')} "
              f"{fmt(x['median_awareness'], '10.3f')} {fmt(x['median_first_solution_time'], '11.4f')}")
    for k, v in targets["met"].items():
        print(f"target {k}: {'met' if v else 'NOT met'}")
    print(f"ratios: {json.dumps({k: v for k, v in targets.items() if k != 'met'})}")
    print(f"results in {a.out}/")


if __name__ == "__main__":
    main()
