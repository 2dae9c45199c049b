#!/usr/bin/python3
"""tools/plot-batch on a real smoke batch: runs `safeplan batch BATCH --out DIR` in a fresh
temporary folder, then plot-batch on it, and checks:
- every expected figure is drawn (not skipped) and every drawn PNG is not blank (more than
  one colour, drawn pixels beyond the background);
- report.html is self-contained (no http: or https:, every src= a data: URI, no <link>,
  no url());
- report.md names every configuration of the database, and the end effectors its runs'
  PLAN.json names (`tips`; both arms: both grippers);
- a second run writes the same report.md and the same PNGs (seeded bootstrap);
- bad input (missing folder, a results.db that is not a database, a database of another
  schema) exits 2 with one line on stderr naming the file, no traceback.

  test_plot_batch.py --safeplan BIN --batch BATCH.yaml --plot-batch TOOL [--expect fig12,fig13,...]
"""
import argparse
import json
import os
import re
import shutil
import sqlite3
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what, flush=True)
    if not ok:
        failures.append(what)


def plot(tool, *args):
    return subprocess.run([tool, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def not_blank(path):
    img = mpimg.imread(path)
    px = img.reshape(-1, img.shape[-1])[:, :3] if img.ndim == 3 else img.reshape(-1, 1)
    colours = np.unique(np.round(px * 255).astype(np.int32), axis=0)
    background = np.all(px >= 0.99, axis=1).mean()  # white-ish share
    return len(colours) > 1 and (1.0 - background) > 0.01, len(colours), 1.0 - background


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--safeplan", required=True)
    p.add_argument("--batch", required=True)
    p.add_argument("--plot-batch", required=True)
    p.add_argument("--expect", default="", help="comma-separated figure keys that must be drawn")
    a = p.parse_args()
    expect = [k for k in a.expect.split(",") if k]

    work = tempfile.mkdtemp(prefix="plot-batch-test-")
    try:
        d = os.path.join(work, "smoke")
        r = subprocess.run([a.safeplan, "batch", a.batch, "--out", d, "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check(r.returncode == 0, f"safeplan batch {a.batch} exits 0 (got {r.returncode}: {r.stderr.strip()[-300:]})")
        if r.returncode != 0:
            return 1

        r = plot(a.plot_batch, d)
        check(r.returncode == 0 and r.stderr == "", f"plot-batch exits 0 silently on stderr (got {r.returncode}: {r.stderr[-500:]})")
        out = os.path.join(d, "report")
        drawn, skipped = {}, {}
        for line in r.stdout.splitlines():
            m = re.match(r"^(\w+): (skipped: (.*)|(.*\.png))$", line)
            if m:
                if m.group(3) is not None:
                    skipped[m.group(1)] = m.group(3)
                else:
                    drawn[m.group(1)] = m.group(4)
        for k in expect:
            check(k in drawn, f"figure {k} drawn" + (f" (skipped: {skipped[k]})" if k in skipped else ""))
        for k, path in sorted(drawn.items()):
            exists = os.path.isfile(path)
            check(exists, f"{k}: {path} exists")
            if exists:
                ok, colours, share = not_blank(path)
                check(ok, f"{k}: not blank ({colours} colours, {100 * share:.1f} % drawn pixels)")
        for f in ("report.md", "report.html"):
            check(os.path.isfile(os.path.join(out, f)), f"{f} exists")
        check(not [f for f in os.listdir(out) if f.startswith(".tmp-")], "no temporary files left in the report folder")

        page = open(os.path.join(out, "report.html"), encoding="utf-8").read()
        check("http:" not in page and "https:" not in page, "report.html has no http: or https:")
        srcs = re.findall(r"""src\s*=\s*["']?([^"'\s>]*)""", page, flags=re.I)
        check(all(s.startswith("data:") for s in srcs), f"report.html: every src= is a data: URI ({len(srcs)} of them)")
        check(len(srcs) == len(drawn), f"report.html embeds every drawn figure ({len(srcs)} images, {len(drawn)} figures)")
        check(not re.search(r"<link\b|url\(|<script\b[^>]*\bsrc", page, flags=re.I), "report.html loads nothing else")

        md = open(os.path.join(out, "report.md"), encoding="utf-8").read()
        con = sqlite3.connect(os.path.join(d, "results.db"))
        names = {row[0] for row in con.execute("SELECT DISTINCT configuration FROM safeplan_runs")}
        names |= {row[0].split("@")[0] for row in con.execute("SELECT name FROM plannerConfigs")}
        con.close()
        check(bool(names), f"the database has configurations ({len(names)})")
        for n in sorted(names):
            check(re.search(r"\|\s*" + re.escape(n) + r"\s*\|", md) is not None, f"report.md lists configuration {n}")
        con = sqlite3.connect(os.path.join(d, "results.db"))
        tips = set()
        for (plan,) in con.execute("SELECT plan FROM safeplan_runs WHERE plan IS NOT NULL"):
            tips.add(", ".join(json.loads(plan).get("tips") or []))
        con.close()
        for t in sorted(x for x in tips if x):
            check(re.search(r"\|\s*end effectors[^|]*\|\s*" + re.escape(t) + r"\s*\|", md) is not None,
                  f"report.md names the end effectors {t}")

        again = os.path.join(work, "again")
        r2 = plot(a.plot_batch, d, "--out", again)
        check(r2.returncode == 0, "plot-batch --out elsewhere exits 0")
        same = [f for f in sorted(os.listdir(out)) if f.endswith(".png") or f == "report.md"]
        for f in same:
            a_, b_ = os.path.join(out, f), os.path.join(again, f)
            equal = os.path.isfile(b_) and open(a_, "rb").read() == open(b_, "rb").read()
            # report.md names the folder it was made from; the rest must be byte-identical.
            if f == "report.md" and os.path.isfile(b_):
                equal = open(a_).read() == open(b_).read().replace(again, out)
            check(equal, f"a rerun writes the same {f}")

        bad = os.path.join(work, "bad")
        os.makedirs(os.path.join(bad, "notdb"))
        with open(os.path.join(bad, "notdb", "results.db"), "w") as f:
            f.write("not a database\n")
        os.makedirs(os.path.join(bad, "schema"))
        con = sqlite3.connect(os.path.join(bad, "schema", "results.db"))
        con.execute("CREATE TABLE something (a INTEGER)")
        con.commit()
        con.close()
        for case, target, names_ in (("missing folder", os.path.join(bad, "missing"), os.path.join(bad, "missing")),
                                     ("not a database", os.path.join(bad, "notdb"), os.path.join(bad, "notdb", "results.db")),
                                     ("wrong schema", os.path.join(bad, "schema"), os.path.join(bad, "schema", "results.db"))):
            r = plot(a.plot_batch, target)
            lines = r.stderr.splitlines()
            check(r.returncode == 2 and len(lines) == 1 and names_ in lines[0] and "Traceback" not in r.stderr
                  and r.stdout == "",
                  f"bad input ({case}): exit 2, one line naming {os.path.basename(names_)} "
                  f"(got {r.returncode}: {r.stderr.strip()!r})")
    finally:
        if failures:
            print(f"kept {work} for inspection", file=sys.stderr)
        else:
            shutil.rmtree(work, ignore_errors=True)
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
