"""report.md and a self-contained report.html (figures as data: URIs) from the same blocks."""
import base64
import html
import os
import re
import tempfile

import numpy as np

from . import stats
from .figures import MIN_SOLVED
from .data import FEATURES
from .roles import describe, single_off

STATUSES = ["solved", "unsolved", "invalid start", "invalid goal", "failed"]

# (column, label, unit, over): over "solved" = the solved runs, "sim" = the simulated runs,
# "rate" = a 0/1 property over all runs of the configuration.
METRICS = [
    ("solved", "solved rate", "", "rate"),
    ("weighted_clearance", "weighted clearance", "m", "solved"),
    ("awareness", "awareness deviation", "rad", "solved"),
    ("first_solution_time", "first-solution time", "s", "solved"),
    ("solution_length", "path length (joint space)", "rad", "solved"),
    ("raw_solution_length", "the planner's path length, before shortening", "rad", "solved"),
    ("shortening_time", "shortening time", "s", "solved"),
    ("time", "planning time", "s", "solved"),
    ("sim_goal_reached", "sim: goal reached", "", "simrate"),
    ("sim_min_clearance_object", "sim: min clearance, objects", "m", "sim"),
    ("sim_min_clearance_limb", "sim: min clearance, limbs", "m", "sim"),
    ("sim_min_clearance_torso", "sim: min clearance, torsos", "m", "sim"),
    ("sim_min_clearance_head", "sim: min clearance, heads", "m", "sim"),
    ("sim_min_weighted_clearance", "sim: min weighted clearance", "m", "sim"),
    ("sim_execution_time", "sim: execution time", "s", "sim"),
    ("sim_executed_weighted_clearance", "sim: the arm's weighted clearance in the planned scene", "m", "sim"),
    ("sim_max_awareness", "sim: max awareness deviation", "rad", "sim"),
    ("sim_time_near_humans", "sim: time near people", "s", "sim"),
    ("sim_contacts", "sim: contacts", "", "sim"),
    ("sim_contact_impulse", "sim: contact impulse", "N s", "sim"),
    ("sim_self_contacts", "sim: self-contacts (the robot touching itself)", "", "sim"),
    ("sim_tracking_rms", "sim: tracking RMS", "rad", "sim"),
]


def role(ctx, c):
    r = ctx.roles
    out = []
    if c is r.all_on:
        out.append("all on (feature study)")
    elif c in r.all_on_candidates:
        out.append("all on")
    if c is r.all_off or c is r.all_off_other:
        out.append("all off (F1)")
    f = single_off(c)
    if f:
        out.append(f"{f} off" + ("" if r.feature_off.get(f) is c else " (outside the feature study)"))
    if c in r.alpha_sets:
        out.append("alpha set")
    if c in r.baselines:
        out.append("baseline")
    return ", ".join(out) or "other"


def _values(ctx, c, column, over):
    b = ctx.batch
    runs = b.by_config.get(c["name"], [])
    if over == "rate":
        return np.array([1.0 if r.get(column) else 0.0 for r in runs])
    vals = []
    for r in runs:
        v = r.get(column)
        if v is None:
            continue
        if over == "solved" and not r.get("solved"):
            continue
        try:
            f = float(v)
        except (TypeError, ValueError):
            continue
        if np.isfinite(f):
            vals.append(f)
    return np.array(vals)


def blocks(ctx, figures, argv_dir):
    b, r = ctx.batch, ctx.roles
    name = b.meta.get("name") or b.experiment.get("name") or os.path.basename(os.path.abspath(b.dir))
    out = [("h", 1, f"Batch report: {name}")]
    info = [
        ("database", b.path),
        ("runs", f"{len(b.runs)} in safeplan_runs ({sum(1 for x in b.runs if x['status'] == 'solved')} solved)"),
        ("budget", ctx.budget),
        ("threads per run", str(b.resolved.get("threads", "?"))),
        ("runs per (scenario, configuration)", str(b.resolved.get("runs", "?"))),
        ("git revision", b.meta.get("revision", "?")),
        ("safeplan version", b.meta.get("safeplan_version", b.experiment.get("version", "?"))),
        ("host", b.meta.get("host", b.experiment.get("hostname", "?"))),
        ("cpu", b.meta.get("cpu", b.experiment.get("cpuinfo", "?"))),
        ("started", b.meta.get("started", b.experiment.get("date", "?"))),
        ("batch hash", b.meta.get("hash", "?")),
    ]
    for label, tips in sorted(b.tips.items()):
        info.append((f"end effectors ({label})" if len(b.tips) > 1 else "end effectors", ", ".join(tips)))
    if b.experiment.get("totaltime") is not None:
        info.append(("total time (experiments.totaltime)", f"{b.experiment['totaltime']} s"))
    out.append(("table", ["", ""], [[k, str(v)] for k, v in info]))

    out.append(("h", 2, "Configurations"))
    out.append(("p", "Roles are read from each configuration's planner, alpha, disabled features, threads, shortening and trajectory "
                     "(`safeplan_batch.resolved`, `plannerConfigs.settings`), not from its name."))
    rows = []
    for c in b.configurations:
        rows.append([c["name"], c["planner"], f"{c['alpha'][0]:g}, {c['alpha'][1]:g}" if c["alpha"] else "–",
                     ("all seven" if set(FEATURES) <= set(c["disable"]) else ", ".join(c["disable"]) or "none"),
                     str(c.get("threads", "?")), c.get("shortening", "?"), c.get("trajectory", "?"), role(ctx, c)])
    out.append(("table", ["configuration", "planner", "alpha", "disabled", "threads", "shortening", "trajectory", "role"],
                rows))

    out.append(("h", 2, "Run counts"))
    rows = []
    for c in b.configurations:
        runs = b.by_config.get(c["name"], [])
        counts = [sum(1 for x in runs if x["status"] == s) for s in STATUSES]
        other = len(runs) - sum(counts)
        rows.append([c["name"], str(len(runs))] + [str(n) for n in counts] + [str(other)])
    out.append(("table", ["configuration", "runs"] + STATUSES + ["other"], rows))
    bad = [x for x in b.runs if x["status"] not in ("solved", "unsolved")]
    if bad:
        groups = {}
        for x in bad:
            groups.setdefault((x["configuration"], x["status"], x.get("reason") or "(no reason recorded)"), []).append(x["run"])
        rows = [[c, s, reason, str(len(rs)), ", ".join(str(v) for v in rs[:20]) + (" …" if len(rs) > 20 else "")]
                for (c, s, reason), rs in sorted(groups.items())]
        out.append(("h", 3, "Runs that failed or could not start"))
        out.append(("table", ["configuration", "status", "reason", "count", "runs"], rows))
    else:
        out.append(("p", "No run failed and none had an invalid start or goal."))

    out.append(("h", 2, "Results per configuration"))
    out.append(("p", "Median, mean and bootstrap 95 % confidence interval of the mean "
                     f"({stats.BOOTSTRAP} resamples, seeded) per configuration. Costs and times are over the solved runs, "
                     "sim metrics over the simulated runs, rates over all runs (failed ones count as 0)."
                     + (" Awareness deviations, planned and simulated, are the worst over the people and over the "
                        "end effectors (" + "; ".join(sorted({", ".join(t) for t in b.tips.values()})) + "): with "
                        "both arms, the worse-seen gripper's." if any(len(t) > 1 for t in b.tips.values()) else "")))
    for column, label, unit, over in METRICS:
        if column not in b.run_columns:
            continue
        rows = []
        for c in b.configurations:
            v = _values(ctx, c, column, "rate" if over == "rate" else ("solved" if over == "solved" else "all"))
            if over in ("sim", "simrate") and v.size == 0:
                continue
            # The same label as the figures' means: the same interval in the table and the figure.
            m, lo, hi = stats.mean_ci(v, f"mean/{c['name']}/{column}")
            med = float(np.median(v)) if v.size and over not in ("rate", "simrate") else np.nan
            rows.append([c["name"], str(v.size), stats.fmt(med, 6), stats.fmt(m, 6), f"[{stats.fmt(lo, 6)}, {stats.fmt(hi, 6)}]"])
        if not rows:
            continue
        out.append(("h", 3, label + (f" [{unit}]" if unit else "")))
        out.append(("table", ["configuration", "n", "median", "mean", "95 % CI"], rows))

    out.append(("h", 2, "F, the reference and the timelines"))
    if ctx.reference is not None:
        how = ("the database's `g score` as written" if ctx.use_db_g else
               "Eq. 2 computed here from the progress columns `best weighted clearance` and `best awareness`")
        out.append(("p", f"F(t) = g(v(t), ref) of Eq. 2 = a1 v1/ref1 + a2 ref2/v2, with v(t) the (weighted clearance, "
                         f"awareness deviation) of the best solution so far, alpha = {ctx.alpha[0]:g}/{ctx.alpha[1]:g} "
                         f"(the all-on configuration's{ctx.alpha_note}), clearances clamped to [1 mm, 1000 m] and deviations "
                         f"floored at 1 mrad as in safety/cost.hpp; larger is better. One fixed reference for the whole "
                         f"batch: ref = ({ctx.reference[0]!r} m, {ctx.reference[1]!r} rad), {ctx.reference_source}. "
                         f"F is {how}. F1 = the all-off configuration, F2 = the configuration shown; the rate is "
                         f"mean F2 / mean F1 at each time, with a bootstrap interval over (scenario, sample) pairs."))
        chk = ctx.g_check()
        if chk is not None:
            out.append(("p", f"Check: Eq. 2 recomputed here from the best costs against this reference and the database's "
                             f"progress `g score` differ by at most {chk[0]:.3g} (relative) over {chk[1]} samples of "
                             f"the configurations with alpha {ctx.alpha[0]:g}/{ctx.alpha[1]:g}."))
    else:
        out.append(("p", "No reference: the batch gives none and no all-off run was solved, so F is not defined."))
    out.append(("p", f"Timelines (`progress` rows) are step functions: every run is read on a common grid of "
                     f"{len(ctx.grid)} times from 0 to {ctx.horizon:g} s, the last sample at or before each time holding. "
                     f"Before its first solution a run has no F and no best cost: it is left out of the means at those "
                     f"times, and a mean over runs with a solution is drawn only where at least "
                     f"{100 * MIN_SOLVED:g} % of the configuration's runs (all of them, failed included) have one. Counters "
                     f"(states, rewire tests) count as 0 before a run's first progress row. Runs without progress rows "
                     f"(failed) are in no timeline; the solved rate (Fig. 17) counts them as unsolved."
                     + ("" if ctx.budget_s else
                        " The budget is in iterations: the grid runs to the end of the slowest run (the last progress "
                        "sample or planning time of any run), and a run that ended earlier holds its final values.")))

    out.append(("h", 2, "Figures"))
    for f in figures:
        out.append(("h", 3, f.title))
        if f.skipped:
            out.append(("p", f"Skipped: {f.skipped}."))
        else:
            out.append(("img", f.file, f.title))
            out.append(("p", f.caption))

    out.append(("h", 2, "Batch file"))
    out.append(("pre", b.meta.get("batch_file") or "(safeplan_batch has no batch_file row)"))
    out.append(("p", f"Written by tools/plot-batch from {argv_dir}."))
    return out


def _md_inline(text):
    return text.replace("|", "\\|")


def markdown(blocks_):
    lines = []
    for blk in blocks_:
        kind = blk[0]
        if kind == "h":
            lines += ["#" * blk[1] + " " + blk[2], ""]
        elif kind == "p":
            lines += [blk[1], ""]
        elif kind == "table":
            header, rows = blk[1], blk[2]
            lines.append("| " + " | ".join(_md_inline(h) for h in header) + " |")
            lines.append("|" + "|".join("---" for _ in header) + "|")
            for row in rows:
                lines.append("| " + " | ".join(_md_inline(x) for x in row) + " |")
            lines.append("")
        elif kind == "pre":
            fence = "```"
            while fence in blk[1]:
                fence += "`"
            lines += [fence + "yaml", blk[1].rstrip("\n"), fence, ""]
        elif kind == "img":
            lines += [f"![{blk[2]}]({blk[1]})", ""]
    return "\n".join(lines)


def _html_inline(text):
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(text))


def html_page(blocks_, out_dir, title):
    body = []
    for blk in blocks_:
        kind = blk[0]
        if kind == "h":
            body.append(f"<h{blk[1]}>{html.escape(blk[2])}</h{blk[1]}>")
        elif kind == "p":
            body.append(f"<p>{_html_inline(blk[1])}</p>")
        elif kind == "table":
            header, rows = blk[1], blk[2]
            t = ["<table>"]
            if any(header):
                t.append("<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>")
            for row in rows:
                t.append("<tr>" + "".join(f"<td>{html.escape(x)}</td>" for x in row) + "</tr>")
            t.append("</table>")
            body.append("\n".join(t))
        elif kind == "pre":
            body.append(f"<pre>{html.escape(blk[1])}</pre>")
        elif kind == "img":
            with open(os.path.join(out_dir, blk[1]), "rb") as f:
                data = base64.b64encode(f.read()).decode("ascii")
            body.append(f'<img alt="{html.escape(blk[2])}" src="data:image/png;base64,{data}">')
    style = ("body{font-family:sans-serif;max-width:1150px;margin:1em auto;padding:0 1em;color:#222}"
             "table{border-collapse:collapse;margin:0.5em 0 1em}td,th{border:1px solid #bbb;padding:2px 8px;"
             "font-size:0.9em;text-align:left}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
             "pre{background:#f6f6f6;padding:0.6em;overflow-x:auto}code{background:#f0f0f0}")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{style}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")


def write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
