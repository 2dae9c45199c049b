"""The figures of the paper's §6.3 (Figs. 12-17) and the simulation's metrics, drawn from a
Batch. Each function returns a Figure (a PNG written, a caption) or a Skip (why not)."""
import os
import tempfile
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import stats  # noqa: E402
from .data import FEATURES  # noqa: E402
from .roles import describe  # noqa: E402

GRID_POINTS = 201     # common time grid, 0 .. horizon
PROFILE_POINTS = 101  # common grid of the fraction of end-effector travel (Fig. 16)
MIN_SOLVED = 0.5      # a mean over solved runs is drawn where at least this share has a solution
SIM_CATEGORIES = ["object", "limb", "torso", "head"]


class Figure:
    def __init__(self, key, file, title, caption):
        self.key, self.file, self.title, self.caption = key, file, title, caption
        self.skipped = None


class Skip:
    def __init__(self, key, title, reason):
        self.key, self.title, self.skipped = key, title, reason
        self.file = None


class Context:
    """What every figure shares: the batch, the roles, the time grid, the colours, the
    reference and alpha of F (Fig. 13), and notes for the report."""

    def __init__(self, batch, roles, out):
        self.batch, self.roles, self.out = batch, roles, out
        self.horizon = batch.horizon()
        self.grid = np.linspace(0.0, self.horizon, GRID_POINTS)
        self.budget_s, self.budget = batch.budget()
        # tab10, then tab20's lighter shades: neighbours in the batch stay distinct.
        palette = list(plt.get_cmap("tab10").colors) + list(plt.get_cmap("tab20").colors[1::2])
        self.colour = {c["name"]: palette[i % len(palette)] for i, c in enumerate(batch.configurations)}
        self.notes = []
        self._define_f()

    # -- F (Eq. 2 against one fixed reference) ------------------------------------------
    def _define_f(self):
        b, r = self.batch, self.roles
        on = r.all_on
        self.alpha = on["alpha"] if on and on["alpha"] else None
        self.alpha_note = ""
        if self.alpha is None:
            alphas = [c["alpha"] for c in b.configurations if c["alpha"]]
            self.alpha = alphas[0] if alphas else [0.7, 0.3]
            self.alpha_note = (" (no all-on configuration gives alpha: "
                               + ("the first configuration's" if alphas else "the planner's default, 0.7/0.3") + ")")
        ref = b.resolved.get("reference")
        self.reference = None
        self.reference_source = None
        if isinstance(ref, (list, tuple)) and len(ref) == 2:
            try:
                self.reference = [float(ref[0]), float(ref[1])]
                self.reference_source = "the batch file's `reference`"
            except (TypeError, ValueError):
                self.reference = None
        if self.reference is None:
            off = r.all_off or r.all_off_other
            src = off["name"] if off else None
            names = [src] if src else [c["name"] for c in b.configurations]
            wc = np.concatenate([b.values(n, "weighted_clearance") for n in names]) if names else np.array([])
            aw = np.concatenate([b.values(n, "awareness") for n in names]) if names else np.array([])
            if len(wc) and len(aw):
                self.reference = [float(np.median(wc)), float(np.median(aw))]
                what = f"configuration {src} (all off)" if src else "all configurations (the batch has no all-off one)"
                self.reference_source = (f"derived: the componentwise median of the final costs (weighted clearance, "
                                         f"awareness) of the solved runs of {what}")
        # The database's `g score` is Eq. 2 against the batch's reference: use it as given
        # when the batch has one; otherwise compute Eq. 2 against the derived reference.
        self.use_db_g = (self.reference_source == "the batch file's `reference`" and "g_score" in b.progress_columns)

    def f_timeline(self, run):
        p = self.batch.progress.get(run)
        if p is None or self.reference is None:
            return np.full(len(self.grid), np.nan)
        if self.use_db_g:
            f = p["g_score"]
        else:
            if "best_weighted_clearance" not in p or "best_awareness" not in p:
                return np.full(len(self.grid), np.nan)
            f = stats.g_score(p["best_weighted_clearance"], p["best_awareness"], self.reference, self.alpha)
        return stats.hold(p["time"], f, self.grid)

    def f_final(self, r):
        if self.reference is None or not r.get("solved"):
            return np.nan
        if self.use_db_g and r.get("g_score") is not None:
            return float(r["g_score"])
        wc, aw = r.get("weighted_clearance"), r.get("awareness")
        if wc is None or aw is None:
            return np.nan
        return float(stats.g_score(wc, aw, self.reference, self.alpha))

    def g_check(self):
        """The largest relative difference between the database's `g score` (progress) and
        Eq. 2 recomputed here from the best costs, over the configurations of alpha F uses;
        only when the batch gives the reference the database's score is computed against."""
        if not self.use_db_g:
            return None
        worst = 0.0
        n = 0
        for c in self.batch.configurations:
            if c["alpha"] != self.alpha:
                continue
            for r in self.batch.by_config.get(c["name"], []):
                p = self.batch.progress.get(r["run"])
                if p is None or "best_weighted_clearance" not in p:
                    continue
                mine = stats.g_score(p["best_weighted_clearance"], p["best_awareness"], self.reference, self.alpha)
                ok = np.isfinite(mine) & np.isfinite(p["g_score"])
                if ok.any():
                    d = np.abs(mine[ok] - p["g_score"][ok]) / np.maximum(np.abs(p["g_score"][ok]), 1e-12)
                    worst = max(worst, float(d.max()))
                    n += int(ok.sum())
        return (worst, n) if n else None

    # -- helpers --------------------------------------------------------------------------
    def runs(self, c):
        return self.batch.by_config.get(c["name"], [])

    def matrix(self, c, column, fill_before=np.nan):
        """Run x grid matrix of a progress column held between samples; runs without
        progress (failed) are left out."""
        rows = []
        for r in self.runs(c):
            p = self.batch.progress.get(r["run"])
            if p is None or column not in p:
                continue
            v = stats.hold(p["time"], p[column], self.grid)
            if fill_before is not None and np.isfinite(fill_before):
                first = np.searchsorted(self.grid, p["time"][0], side="left") if len(p["time"]) else len(self.grid)
                v[:first] = fill_before
            rows.append(v)
        return np.array(rows) if rows else np.empty((0, len(self.grid)))

    def label(self, c, n=None):
        n = len(self.runs(c)) if n is None else n
        return f"{c['name']} ({describe(c)}, n={n})"

    def title(self, text, runs):
        return f"{text}\n{runs} runs, budget {self.budget}"

    def save(self, fig, file):
        os.makedirs(self.out, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".png", dir=self.out)
        os.close(fd)
        try:
            fig.savefig(tmp, format="png", dpi=100, metadata={"Software": None})
            os.replace(tmp, os.path.join(self.out, file))
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        finally:
            plt.close(fig)


def _solved_share(m):
    """Share of runs (rows) that have a value at each grid time."""
    if m.shape[0] == 0:
        return np.zeros(m.shape[1])
    return np.isfinite(m).mean(axis=0)


def _band(ax, x, mean, lo, hi, colour, label, style="-"):
    ax.plot(x, mean, style, color=colour, label=label, lw=1.6)
    ax.fill_between(x, lo, hi, color=colour, alpha=0.18, lw=0)


def _where(share_a, share_b=None):
    ok = share_a >= MIN_SOLVED
    if share_b is not None:
        ok &= share_b >= MIN_SOLVED
    return ok


def _masked(v, ok):
    v = np.array(v, dtype=float)
    v[~ok] = np.nan
    return v


# -- Fig. 12 -------------------------------------------------------------------------------
def fig12(ctx):
    key, title = "fig12", "Fig. 12: cost results per configuration (alpha sets and baselines)"
    r = ctx.roles
    confs = r.alpha_sets + r.baselines
    confs = [c for c in confs if ctx.batch.values(c["name"], "weighted_clearance").size]
    if not confs:
        return Skip(key, title, "no all-on BiRRTStar configuration (an alpha set) or baseline planner with a solved run")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    n_total = sum(len(ctx.runs(c)) for c in confs)
    finals = []
    for ax, column, unit, what in ((axes[0], "weighted_clearance", "m", "mean weighted clearance"),
                                   (axes[1], "awareness", "rad", "mean awareness deviation")):
        for i, c in enumerate(confs):
            v = ctx.batch.values(c["name"], column)
            m, lo, hi = stats.mean_ci(v, f"mean/{c['name']}/{column}")
            ax.bar(i, m, color=ctx.colour[c["name"]], alpha=0.85)
            ax.errorbar(i, m, yerr=[[m - lo], [hi - m]], color="black", capsize=5, lw=1.2)
            finals.append((c["name"], what, m, lo, hi, unit))
        ax.set_xticks(range(len(confs)))
        ax.set_xticklabels([f"{c['name']}\n{describe(c)}\nn={len(ctx.batch.values(c['name'], column))}/{len(ctx.runs(c))}"
                            for c in confs], fontsize=8)
        ax.set_ylabel(f"{what} [{unit}]")
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(ctx.title("Fig. 12: final path cost per configuration (mean of solved runs, bootstrap 95 % CI)", n_total))
    fig.tight_layout()
    ctx.save(fig, "fig12-costs.png")
    parts = "; ".join(f"{n} {w} {stats.fmt(m)} [{stats.fmt(lo)}, {stats.fmt(hi)}] {u}" for n, w, m, lo, hi, u in finals)
    return Figure(key, "fig12-costs.png", title,
                  "Mean final weighted clearance (left, larger is safer) and awareness deviation (right, smaller is "
                  f"better) of the solved runs of each alpha set and baseline planner: {parts}.")


# -- Fig. 13 -------------------------------------------------------------------------------
def _paired(ctx, confs, per_run):
    """Aligned run matrices: one row per (scenario, sample) key of any of the configurations."""
    keys = sorted({(r["scenario"], r["sample"]) for c in confs for r in ctx.runs(c)},
                  key=lambda k: (k[0] if k[0] is not None else -1, k[1] if k[1] is not None else -1))
    index = {k: i for i, k in enumerate(keys)}
    out = []
    for c in confs:
        m = np.full((len(keys), len(ctx.grid)), np.nan)
        for r in ctx.runs(c):
            m[index[(r["scenario"], r["sample"])]] = per_run(r)
        out.append(m)
    return out


def fig13(ctx):
    key, title = "fig13", "Fig. 13: improvement rate F2/F1 over time"
    r = ctx.roles
    f1 = r.all_off or r.all_off_other
    if r.all_on is None or f1 is None:
        return Skip(key, title, "needs an all-on and an all-off BiRRTStar configuration")
    if ctx.reference is None:
        return Skip(key, title, "no reference cost: the batch gives none and the all-off configuration has no solved run")
    confs = [r.all_on] + [r.feature_off[f] for f in FEATURES if f in r.feature_off]
    mats = _paired(ctx, [f1] + confs, lambda run: ctx.f_timeline(run["run"]))
    den = mats[0]
    share_den = np.array([np.isfinite(den[:, j]).sum() for j in range(den.shape[1])]) / max(len(ctx.runs(f1)), 1)
    fig, ax = plt.subplots(figsize=(10, 5.2))
    ends = []
    n_total = len(ctx.runs(f1))
    for c, num in zip(confs, mats[1:]):
        n_total += len(ctx.runs(c))
        ratio, lo, hi = stats.timeline_ratio(num, den, f"fig13/{c['name']}")
        share = np.isfinite(num).sum(axis=0) / max(len(ctx.runs(c)), 1)
        ok = _where(share, share_den)
        style = "-" if c is r.all_on else "--"
        _band(ax, ctx.grid, _masked(ratio, ok), _masked(lo, ok), _masked(hi, ok), ctx.colour[c["name"]],
              ctx.label(c), style)
        if ok[-1]:
            ends.append((c["name"], describe(c), ratio[-1], lo[-1], hi[-1]))
    ax.axhline(1.0, color="grey", lw=1, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"F2 / F1 (F1 = {f1['name']}, all off)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_xlim(0, ctx.horizon)
    ref = f"reference ({stats.fmt(ctx.reference[0])} m, {stats.fmt(ctx.reference[1])} rad), alpha {ctx.alpha[0]:g}/{ctx.alpha[1]:g}"
    fig.suptitle(ctx.title(f"Fig. 13: improvement rate F2/F1 over time, F = g(best cost, {ref})", n_total), fontsize=10)
    fig.tight_layout()
    ctx.save(fig, "fig13-improvement.png")
    parts = "; ".join(f"{n} ({d}) {stats.fmt(m)} [{stats.fmt(lo)}, {stats.fmt(hi)}]" for n, d, m, lo, hi in ends)
    return Figure(key, "fig13-improvement.png", title,
                  "Ratio of the mean F of each configuration to the mean F of the all-off configuration at each time "
                  "(paired by sample; above 1 is better than all off); at the end of the budget: "
                  + (parts or "no configuration has a solution in enough runs") + ".")


# -- Fig. 14 -------------------------------------------------------------------------------
def fig14(ctx):
    key, title = "fig14", "Fig. 14: states and rewire tests over time"
    r = ctx.roles
    columns = [c for c in ("states", "rewire_tests", "rewire_skipped") if c in ctx.batch.progress_columns]
    if r.all_on is None or not r.feature_off:
        return Skip(key, title, "needs an all-on BiRRTStar configuration and at least one with a single feature off")
    if not {"states", "rewire_tests"} <= set(columns):
        return Skip(key, title, "progress has no `states` or no `rewire_tests` column")
    confs = [r.all_on] + [r.feature_off[f] for f in FEATURES if f in r.feature_off]
    fig, axes = plt.subplots(1, len(columns), figsize=(5.2 * len(columns), 4.8))
    ends = []
    n_total = sum(len(ctx.runs(c)) for c in confs)
    for ax, column in zip(axes, columns):
        for c in confs:
            m = ctx.matrix(c, column, fill_before=0.0)
            if m.shape[0] == 0:
                continue
            mean, lo, hi = stats.timeline_mean(m, f"fig14/{c['name']}/{column}")
            _band(ax, ctx.grid, mean, lo, hi, ctx.colour[c["name"]], ctx.label(c, m.shape[0]),
                  "-" if c is r.all_on else "--")
            ends.append((column, c["name"], mean[-1]))
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"mean {column.replace('_', ' ')}")
        ax.grid(alpha=0.3)
        ax.set_xlim(0, ctx.horizon)
    axes[0].legend(fontsize=7, loc="upper left")
    fig.suptitle(ctx.title("Fig. 14: states in the trees and rewire tests over time (mean, bootstrap 95 % CI)", n_total))
    fig.tight_layout()
    ctx.save(fig, "fig14-states-rewires.png")
    parts = "; ".join(f"{n} {col.replace('_', ' ')} {stats.fmt(v, 5)}" for col, n, v in ends if col == "states")
    return Figure(key, "fig14-states-rewires.png", title,
                  "Mean counters of the planner over time (" + ", ".join(c.replace("_", " ") for c in columns)
                  + "), all on against each feature off; states at the end of the budget: " + parts + ".")


# -- Fig. 15 -------------------------------------------------------------------------------
def fig15(ctx):
    key, title = "fig15", "Fig. 15: each objective over time, all on vs all off"
    r = ctx.roles
    off = r.all_off or r.all_off_other
    if r.all_on is None or off is None:
        return Skip(key, title, "needs an all-on and an all-off BiRRTStar configuration")
    need = {"best_weighted_clearance", "best_awareness"}
    if not need <= ctx.batch.progress_columns:
        return Skip(key, title, "progress has no `best weighted clearance` or `best awareness` column")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    ends = []
    n_total = len(ctx.runs(r.all_on)) + len(ctx.runs(off))
    for ax, column, unit in ((axes[0], "best_weighted_clearance", "m"), (axes[1], "best_awareness", "rad")):
        for c in (r.all_on, off):
            m = ctx.matrix(c, column)
            if m.shape[0] == 0:
                continue
            mean, lo, hi = stats.timeline_mean(m, f"fig15/{c['name']}/{column}")
            ok = _where(np.isfinite(m).sum(axis=0) / max(len(ctx.runs(c)), 1))
            _band(ax, ctx.grid, _masked(mean, ok), _masked(lo, ok), _masked(hi, ok), ctx.colour[c["name"]],
                  ctx.label(c))
            if ok[-1]:
                ends.append((column, c["name"], mean[-1], lo[-1], hi[-1], unit))
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"mean {column.replace('_', ' ')} [{unit}]")
        ax.grid(alpha=0.3)
        ax.set_xlim(0, ctx.horizon)
        ax.legend(fontsize=8)
    fig.suptitle(ctx.title("Fig. 15: each objective of the best solution over time (mean of runs with a solution, "
                           "bootstrap 95 % CI)", n_total), fontsize=10)
    fig.tight_layout()
    ctx.save(fig, "fig15-objectives.png")
    parts = "; ".join(f"{n} {col.replace('_', ' ')} {stats.fmt(m)} [{stats.fmt(lo)}, {stats.fmt(hi)}] {u}"
                      for col, n, m, lo, hi, u in ends)
    return Figure(key, "fig15-objectives.png", title,
                  "Weighted clearance (left) and awareness deviation (right) of the best solution so far, all features on "
                  "against all off; at the end of the budget: " + (parts or "too few runs with a solution") + ".")


# -- Fig. 16 -------------------------------------------------------------------------------
def fig16(ctx):
    key, title = "fig16", "Fig. 16: cost profile along the path, layer 2 on vs off"
    if not ctx.batch.has_profile:
        return Skip(key, title, "the database has no safeplan_profile table")
    pair = ctx.roles.feature_pair("layer2")
    if pair is None:
        return Skip(key, title, "needs an all-on BiRRTStar configuration and the same with only `layer2` disabled")
    x = np.linspace(0.0, 1.0, PROFILE_POINTS)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    typical = []
    n_total = 0
    for c in pair:
        runs = [r for r in ctx.runs(c) if r["run"] in ctx.batch.profile and len(ctx.batch.profile[r["run"]]["s"]) >= 2]
        if not runs:
            continue
        n_total += len(runs)
        finals = np.array([ctx.f_final(r) for r in runs])
        if np.isfinite(finals).any():
            med = np.nanmedian(finals)
            pick = min((i for i in range(len(runs)) if np.isfinite(finals[i])),
                       key=lambda i: (abs(finals[i] - med), runs[i]["run"]))
        else:
            pick = 0
        typical.append((c["name"], runs[pick]["run"], finals[pick]))
        for ax, column in ((axes[0], "weighted_clearance"), (axes[1], "awareness")):
            curves = []
            for r in runs:
                p = ctx.batch.profile[r["run"]]
                s = p["s"] - p["s"][0]
                u = s / s[-1] if s[-1] > 0 else np.linspace(0, 1, len(s))
                curves.append(np.interp(x, u, p[column]))
            curves = np.array(curves)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                q25, q75 = np.percentile(curves, [25, 75], axis=0)
                q05, q95 = np.percentile(curves, [5, 95], axis=0)
            colour = ctx.colour[c["name"]]
            ax.fill_between(x, q05, q95, color=colour, alpha=0.10, lw=0)
            ax.fill_between(x, q25, q75, color=colour, alpha=0.22, lw=0)
            ax.plot(x, curves[pick], color=colour, lw=1.8,
                    label=f"{c['name']} ({describe(c)}): run {runs[pick]['run']}, n={len(runs)}")
    if not typical:
        plt.close(fig)
        return Skip(key, title, "no run of the layer-2 pair has a cost profile")
    axes[0].set_ylabel("weighted clearance [m]")
    axes[1].set_ylabel("awareness deviation [rad]")
    for ax in axes:
        ax.set_xlabel("fraction of the end-effector travel along the path")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(ctx.title("Fig. 16: cost along the final path, the median run (line), 25-75 % and 5-95 % of runs "
                           "(bands)", n_total), fontsize=10)
    fig.tight_layout()
    ctx.save(fig, "fig16-profile.png")
    parts = "; ".join(f"{n}: run {run} (F {stats.fmt(f)})" for n, run, f in typical)
    return Figure(key, "fig16-profile.png", title,
                  "Weighted clearance and awareness deviation along the final path (end-effector travel normalised to "
                  "0..1; with several end effectors, as with both arms, the travel of whichever moved farthest from "
                  "sample to sample, and the deviation the worst over them) with layer 2 on and off: the run of median "
                  f"final F of each configuration and the spread of all runs; typical runs {parts}.")


# -- Fig. 17 -------------------------------------------------------------------------------
def fig17(ctx):
    key, title = "fig17", "Fig. 17: rate of runs with a valid solution over time, anytime on vs off"
    pair = ctx.roles.feature_pair("anytime", prefer_threads=1)
    if pair is None:
        return Skip(key, title, "needs an all-on BiRRTStar configuration and the same with only `anytime` disabled")
    fig, ax = plt.subplots(figsize=(10, 5))
    ends = []
    n_total = 0
    for c in pair:
        runs = ctx.runs(c)
        n_total += len(runs)
        m = np.array([[1.0 if (r.get("solved") and r.get("first_solution_time") is not None
                               and r["first_solution_time"] <= t) else 0.0 for t in ctx.grid] for r in runs])
        mean, lo, hi = stats.rate_ci(m, f"fig17/{c['name']}")
        _band(ax, ctx.grid, mean, lo, hi, ctx.colour[c["name"]], ctx.label(c), "-" if not c["disable"] else "--")
        half = ctx.grid[np.argmax(mean >= 0.5)] if (mean >= 0.5).any() else None
        ends.append((c["name"], describe(c), mean[-1], half))
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlim(0, ctx.horizon)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("share of runs with a valid solution")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    threads = pair[0].get("threads")
    tnote = f"{threads} thread{'s' if threads != 1 else ''} per run" if threads is not None else "threads per run unknown"
    fig.suptitle(ctx.title(f"Fig. 17: rate of runs with a valid solution over time ({tnote}; bootstrap 95 % CI)", n_total))
    fig.tight_layout()
    ctx.save(fig, "fig17-solved-rate.png")
    parts = "; ".join(f"{n} ({d}) {stats.fmt(m)} at the end" + (f", half solved by {h:.3g} s" if h is not None else "")
                      for n, d, m, h in ends)
    return Figure(key, "fig17-solved-rate.png", title,
                  f"Share of all runs (failed runs count as unsolved) whose first solution came by each time, {tnote}: "
                  f"{parts}.")


# -- Simulation ----------------------------------------------------------------------------
def fig_sim(ctx):
    key, title = "sim", "Simulation: minimum clearance per category, contacts, time near people"
    b = ctx.batch
    cols = [f"sim_min_clearance_{k}" for k in SIM_CATEGORIES] + ["sim_contacts", "sim_time_near_humans"]
    present = [c for c in cols if c in b.run_columns]
    confs = [c for c in b.configurations
             if any(b.values(c["name"], col, solved_only=False).size for col in present)]
    if not present or not confs:
        return Skip(key, title, "no run was simulated (every sim_* column is NULL or absent)")
    fig, axes = plt.subplots(2, 3, figsize=(14, 8.5))
    axes = axes.ravel()
    n_total = max(sum(b.values(c["name"], col, solved_only=False).size for c in confs) for col in present)
    for ax, col in zip(axes, cols):
        ax.set_title(col.replace("_", " "), fontsize=10)
        if col not in present:
            ax.text(0.5, 0.5, "not in the database", ha="center", va="center", transform=ax.transAxes)
            continue
        data = [b.values(c["name"], col, solved_only=False) for c in confs]
        pos = [i for i, d in enumerate(data) if d.size]
        if col == "sim_contacts":
            top = 0.0
            for i in pos:
                m, lo, hi = stats.mean_ci(data[i], f"mean/{confs[i]['name']}/{col}")
                ax.bar(i, m, color=ctx.colour[confs[i]["name"]], alpha=0.85)
                ax.errorbar(i, m, yerr=[[m - lo], [hi - m]], color="black", capsize=4)
                ax.annotate(stats.fmt(m, 3), (i, hi), textcoords="offset points", xytext=(0, 3), ha="center", fontsize=7)
                top = max(top, hi)
            ax.set_ylim(0, max(1.0, 1.15 * top))  # no contact at all still reads as 0 on a scale
            ax.set_ylabel("mean contacts per run")
        elif pos:
            bp = ax.boxplot([data[i] for i in pos], positions=pos, widths=0.6, patch_artist=True, showfliers=True)
            for patch, i in zip(bp["boxes"], pos):
                patch.set_facecolor(ctx.colour[confs[i]["name"]])
                patch.set_alpha(0.6)
            ax.set_ylabel("[s]" if col == "sim_time_near_humans" else "[m]")
        ax.set_xticks(range(len(confs)))
        ax.set_xticklabels([f"{c['name']} ({d.size})" for c, d in zip(confs, data)], fontsize=7, rotation=40, ha="right")
        ax.set_xlim(-0.7, len(confs) - 0.3)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(ctx.title("Simulated execution: distributions per configuration (boxes: quartiles, whiskers 1.5 IQR; "
                           "contacts: mean, bootstrap 95 % CI)", n_total), fontsize=10)
    fig.tight_layout()
    ctx.save(fig, "sim-metrics.png")
    return Figure(key, "sim-metrics.png", title,
                  "Distributions over the simulated runs of each configuration of the minimum clearance to objects, limbs, "
                  "torsos and heads during execution, the mean number of distinct contacts and the time a person was "
                  "nearer than the simulation's threshold.")


ALL = [fig12, fig13, fig14, fig15, fig16, fig17, fig_sim]
FILES = {"fig12": "fig12-costs.png", "fig13": "fig13-improvement.png", "fig14": "fig14-states-rewires.png",
         "fig15": "fig15-objectives.png", "fig16": "fig16-profile.png", "fig17": "fig17-solved-rate.png",
         "sim": "sim-metrics.png"}
