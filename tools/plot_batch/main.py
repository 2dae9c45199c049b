"""The command: read DIR/results.db, draw the figures, write report.md and report.html."""
import argparse
import os
import sys

from .data import Batch, BadInput


def main(argv):
    p = argparse.ArgumentParser(prog="plot-batch", description=(
        "Figures (the paper's Figs. 12-17, simulation metrics) and report.md / report.html "
        "from a batch folder's results.db. Exit 0, 2 on bad input."))
    p.add_argument("dir", metavar="DIR", help="the folder `safeplan batch --out DIR` wrote")
    p.add_argument("--out", metavar="OUT", help="where the report goes (default DIR/report)")
    a = p.parse_args(argv)
    try:
        batch = Batch(a.dir)
    except BadInput as e:
        print(f"plot-batch: {e}", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.dir, "report")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        print(f"plot-batch: {out}: cannot create the report folder ({e.strerror})", file=sys.stderr)
        return 2

    # Imported here: matplotlib takes a while, and bad input should not wait for it.
    from . import figures, report
    from .roles import Roles

    try:
        return _report(batch, out, a.dir, Roles, figures, report)
    except Exception as e:  # a bug here, or content the schema allows but nothing foresaw
        if os.environ.get("PLOT_BATCH_TRACEBACK"):
            raise
        print(f"plot-batch: {batch.path}: internal error ({type(e).__name__}: {e}; "
              f"PLOT_BATCH_TRACEBACK=1 shows where)", file=sys.stderr)
        return 1


def _report(batch, out, directory, Roles, figures, report):
    roles = Roles(batch)
    ctx = figures.Context(batch, roles, out)
    done = [f(ctx) for f in figures.ALL]
    for f in done:  # a figure skipped now must not leave an older report's PNG behind
        stale = os.path.join(out, figures.FILES[f.key])
        if f.skipped and os.path.exists(stale):
            os.unlink(stale)
    blocks = report.blocks(ctx, done, directory)
    report.write_atomic(os.path.join(out, "report.md"), report.markdown(blocks))
    name = batch.meta.get("name") or "batch"
    report.write_atomic(os.path.join(out, "report.html"), report.html_page(blocks, out, f"Batch report: {name}"))
    for f in done:
        print(f"{f.key}: {'skipped: ' + f.skipped if f.skipped else os.path.join(out, f.file)}")
    print(os.path.join(out, "report.md"))
    print(os.path.join(out, "report.html"))
    return 0
