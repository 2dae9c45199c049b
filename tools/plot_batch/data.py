"""Reads a batch's results.db (batch/README.md) into plain Python and numpy structures.

Only the database is read. Every problem with the input is a BadInput naming the file and
what was expected; the command prints it as one line and exits 2.
"""
import json
import math
import os
import re
import sqlite3

import numpy as np

# The planner features of BiRRTStar (README, issue 4); `disable: all` resolves to all seven.
FEATURES = ["rejection", "fast_estimation", "local_biasing", "anytime", "layer2", "cforest", "pruning"]

# Tables and columns the report cannot do without (the rest are optional: figures that need
# them are skipped and the report says so).
REQUIRED = {
    "experiments": ["id"],
    "plannerConfigs": ["id", "name"],
    "runs": ["id", "plannerid", "solved", "first_solution_time", "weighted_clearance", "awareness"],
    "progress": ["runid", "time"],
    "safeplan_batch": ["key", "value"],
    "safeplan_runs": ["run", "configuration", "status", "reason", "sample", "scenario"],
}


class BadInput(Exception):
    pass


def column_key(name):
    """OMPL's parser names a column after the log's property with spaces as '_'; compare
    names case-insensitively with every other non-alphanumeric character as '_' too."""
    return re.sub(r"[^0-9a-z]+", "_", name.strip().lower()).strip("_")


def _finite(v):
    if v is None:
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _pair(a):
    if isinstance(a, (list, tuple)) and len(a) == 2:
        try:
            return [float(a[0]), float(a[1])]
        except (TypeError, ValueError):
            return None
    return None


def _settings(text):
    """plannerConfigs.settings: JSON, or OMPL's `key = value` lines (each ending in `;`)."""
    if not text:
        return {}
    try:
        c = json.loads(text)
        if isinstance(c, dict):
            return dict(c)
    except (TypeError, ValueError):
        pass
    c = {}
    for line in re.split(r"\n;?|;", text):
        if "=" in line:
            k, v = (x.strip() for x in line.split("=", 1))
            c[column_key(k)] = v
    out = {}
    if "planner" in c:
        out["planner"] = c["planner"]
    if c.get("disable") and c["disable"] != "none":
        out["disable"] = [x.strip() for x in c["disable"].split(",") if x.strip()]
    if "alpha" in c:
        out["alpha"] = [x.strip() for x in c["alpha"].split(",")]
    if "threads" in c:
        try:
            out["threads"] = int(c["threads"])
        except ValueError:
            pass
    return out


class Batch:
    """Everything the figures and the report use, read once."""

    def __init__(self, directory):
        self.dir = directory
        self.path = os.path.join(directory, "results.db")
        if os.path.exists(directory) and not os.path.isdir(directory):
            raise BadInput(f"{directory}: not a directory (expected a batch folder holding results.db)")
        if not os.path.isdir(directory):
            raise BadInput(f"{directory}: no such directory (expected a batch folder holding results.db)")
        if not os.path.isfile(self.path):
            raise BadInput(f"{self.path}: no such file (expected the results database `safeplan batch` writes)")
        with open(self.path, "rb") as f:
            head = f.read(16)
        if head != b"SQLite format 3\x00":
            raise BadInput(f"{self.path}: not an SQLite database (expected the results database of `safeplan batch`)")
        try:
            con = sqlite3.connect(f"file:{os.path.abspath(self.path)}?mode=ro", uri=True)
            try:
                self._read(con)
            finally:
                con.close()
        except sqlite3.Error as e:
            raise BadInput(f"{self.path}: unreadable results database ({e})")

    # -- reading ------------------------------------------------------------------------
    def _columns(self, con, table):
        return [r[1] for r in con.execute(f'PRAGMA table_info("{table}")')]

    def _read(self, con):
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        missing = [t for t in REQUIRED if t not in tables]
        if missing:
            raise BadInput(f"{self.path}: not a safeplan batch results database (missing table"
                           f"{'s' if len(missing) > 1 else ''} {', '.join(missing)}; expected the schema of batch/README.md)")
        self.columns = {}
        for t in list(REQUIRED) + [t for t in ("safeplan_profile", "safeplan_contacts", "safeplan_path", "enums") if t in tables]:
            cols = self._columns(con, t)
            self.columns[t] = {column_key(c): c for c in cols}
            need = [c for c in REQUIRED.get(t, []) if column_key(c) not in self.columns[t]]
            if need:
                raise BadInput(f"{self.path}: table {t} lacks column{'s' if len(need) > 1 else ''} {', '.join(need)} "
                               f"(expected the schema of batch/README.md)")
        self.has_profile = "safeplan_profile" in tables and all(
            k in self.columns["safeplan_profile"] for k in ("run", "s", "weighted_clearance", "awareness"))

        self.meta = {k: v for k, v in con.execute("SELECT key, value FROM safeplan_batch")}
        if "resolved" not in self.meta:
            raise BadInput(f"{self.path}: safeplan_batch has no `resolved` row (expected the resolved batch as JSON)")
        try:
            self.resolved = json.loads(self.meta["resolved"])
        except (TypeError, ValueError) as e:
            raise BadInput(f"{self.path}: safeplan_batch `resolved` is not JSON ({e})")
        if not isinstance(self.resolved, dict):
            raise BadInput(f"{self.path}: safeplan_batch `resolved` is not a JSON object")
        exp = con.execute("SELECT * FROM experiments ORDER BY id LIMIT 1")
        names = [d[0] for d in exp.description]
        row = exp.fetchone()
        self.experiment = dict(zip(names, row)) if row else {}

        self._read_configurations(con)
        self._read_tips(con)
        self._read_runs(con)
        self._read_progress(con)
        self._read_profile(con)

    def _read_configurations(self, con):
        """Configurations in batch order: the resolved batch's list, completed from
        plannerConfigs.settings (JSON) for any the resolved batch does not describe."""
        confs = []
        for c in self.resolved.get("configurations") or []:
            if isinstance(c, dict) and "name" in c:
                confs.append(dict(c))
        known = {c["name"] for c in confs}
        for name, settings in con.execute(f'SELECT name, {self.columns["plannerConfigs"].get("settings", "NULL")} '
                                          f'FROM plannerConfigs ORDER BY id'):
            base = name.split("@")[0]
            if base in known:
                continue
            c = _settings(settings)
            c["name"] = base
            confs.append(c)
            known.add(base)
        batch_threads = self.resolved.get("threads")
        used = self._used_settings(con)
        for c in confs:
            c["planner"] = str(c.get("planner", "birrtstar"))
            c["alpha"] = _pair(c.get("alpha"))
            c["alpha_source"] = "batch file" if c["alpha"] else None
            if c["alpha"] is None and _pair(used.get(c["name"], {}).get("alpha")):
                # No alpha in the batch file: the scenario's, as the runs' PLAN.json says.
                c["alpha"] = _pair(used[c["name"]]["alpha"])
                c["alpha_source"] = "the scenario's (PLAN.json settings of its runs)"
            d = c.get("disable") or []
            if d == "all":
                d = list(FEATURES)
            if isinstance(d, str):
                d = [d]
            c["disable"] = sorted(str(x) for x in d)
            if c.get("threads") is None:
                c["threads"] = used.get(c["name"], {}).get("threads", batch_threads)
            # Issue 14's keys; a batch resolved before them ran neither (batch_file.cpp).
            c["shortening"] = str(c.get("shortening", "none"))
            c["trajectory"] = str(c.get("trajectory", "rest-to-rest"))
        self.configurations = confs

    def _read_tips(self, con):
        """Per scenario label, the end effectors (the robot group's tips) its runs' PLAN.json
        names (`tips`; both arms: two); empty for databases written before PLAN.json had it."""
        self.tips = {}
        if "plan" not in self.columns["safeplan_runs"]:
            return
        labels = [s.get("label") for s in (self.resolved.get("scenarios") or []) if isinstance(s, dict)]
        rows = []
        try:  # SQLite's JSON functions, so that no path is read into Python
            rows = list(con.execute("SELECT scenario, json_extract(plan, '$.tips') FROM safeplan_runs WHERE run IN "
                                    "(SELECT MIN(run) FROM safeplan_runs WHERE plan IS NOT NULL GROUP BY scenario)"))
        except sqlite3.OperationalError:
            for scenario, plan in con.execute("SELECT scenario, plan FROM safeplan_runs WHERE run IN (SELECT MIN(run) "
                                              "FROM safeplan_runs WHERE plan IS NOT NULL GROUP BY scenario)"):
                try:
                    rows.append((scenario, json.dumps(json.loads(plan).get("tips"))))
                except (ValueError, AttributeError):
                    continue
        for scenario, tips in rows:
            try:
                names = json.loads(tips) if tips else None
            except ValueError:
                continue
            if not isinstance(names, list) or not names:
                continue
            i = int(scenario) if isinstance(scenario, int) or str(scenario).isdigit() else None
            label = labels[i] if i is not None and 0 <= i < len(labels) and labels[i] else f"scenario {scenario}"
            self.tips[str(label)] = [str(n) for n in names]

    def _used_settings(self, con):
        """Per configuration, the planner settings its first planned run used (PLAN.json's
        `settings`: alpha, threads), from safeplan_runs.plan."""
        if "plan" not in self.columns["safeplan_runs"]:
            return {}
        first = ('SELECT configuration, {} FROM safeplan_runs WHERE run IN (SELECT MIN(run) FROM safeplan_runs '
                 'WHERE plan IS NOT NULL GROUP BY configuration)')
        out = {}
        try:  # SQLite's JSON functions, so that no path is read into Python
            for name, alpha, threads in con.execute(first.format(
                    "json_extract(plan, '$.settings.alpha'), json_extract(plan, '$.settings.threads')")):
                out[str(name).split("@")[0]] = {"alpha": json.loads(alpha) if alpha else None, "threads": threads}
        except (sqlite3.OperationalError, ValueError):
            for name, plan in con.execute(first.format("plan")):
                try:
                    st = json.loads(plan).get("settings") or {}
                except (ValueError, AttributeError):
                    continue
                out[str(name).split("@")[0]] = {"alpha": st.get("alpha"), "threads": st.get("threads")}
        return out

    def _read_runs(self, con):
        rc = self.columns["runs"]
        # safeplan_runs' own columns keep their names; a runs column of the same name is
        # read as runs_NAME (runs.status is OMPL's enum, safeplan_runs.status the text).
        own = ("run", "configuration", "scenario", "sample", "status", "reason")
        sel = ", ".join(f'r."{c}" AS "{"runs_" + k if k in own else k}"' for k, c in rc.items() if k != "id")
        q = (f'SELECT s.run, s.configuration, s.scenario, s.sample, s.status, s.reason, {sel} '
             f'FROM safeplan_runs s LEFT JOIN runs r ON r."{rc["id"]}" = s.run ORDER BY s.run')
        cur = con.execute(q)
        names = [d[0] for d in cur.description]
        self.runs = []
        numeric = [k for k in names if k not in ("configuration", "status", "reason")]
        for row in cur:
            r = dict(zip(names, row))
            for k in numeric:  # a value that is not a finite number is NULL to the figures
                v = r[k]
                if not isinstance(v, int) or isinstance(v, bool):
                    r[k] = _finite(v)
            r["configuration"] = str(r["configuration"])
            r["status"] = str(r["status"])
            r["solved"] = bool(r["solved"]) if r.get("solved") is not None else r["status"] == "solved"
            self.runs.append(r)
        self.run_columns = set(rc)
        names_known = {c["name"] for c in self.configurations}
        for r in self.runs:
            base = r["configuration"].split("@")[0]
            if r["configuration"] not in names_known and base in names_known:
                r["configuration"] = base  # NAME@SCENARIO, as plannerConfigs names it
            if r["configuration"] not in names_known:
                self.configurations.append({"name": r["configuration"], "planner": "?", "alpha": None,
                                            "disable": [], "threads": self.resolved.get("threads")})
                names_known.add(r["configuration"])
        self.by_config = {c["name"]: [r for r in self.runs if r["configuration"] == c["name"]] for c in self.configurations}

    def _read_progress(self, con):
        pc = self.columns["progress"]
        keys = [k for k in pc if k not in ("runid",)]
        cur = con.execute(f'SELECT "{pc["runid"]}", ' + ", ".join(f'"{pc[k]}"' for k in keys) +
                          f' FROM progress ORDER BY "{pc["runid"]}", "{pc["time"]}"')
        rows = {}
        for row in cur:
            rows.setdefault(row[0], []).append(row[1:])
        self.progress_columns = set(keys)
        self.progress = {}
        for run, rs in rows.items():
            cols = list(zip(*rs))
            self.progress[run] = {k: np.array([_finite(v) if _finite(v) is not None else np.nan for v in col], dtype=float)
                                  for k, col in zip(keys, cols)}

    def _read_profile(self, con):
        self.profile = {}
        if not self.has_profile:
            return
        pc = self.columns["safeplan_profile"]
        order = f'"{pc["i"]}"' if "i" in pc else f'"{pc["s"]}"'
        cur = con.execute(f'SELECT "{pc["run"]}", "{pc["s"]}", "{pc["weighted_clearance"]}", "{pc["awareness"]}" '
                          f'FROM safeplan_profile ORDER BY "{pc["run"]}", {order}')
        rows = {}
        for run, s, w, a in cur:
            if _finite(s) is None or _finite(w) is None or _finite(a) is None:
                continue
            rows.setdefault(run, []).append((float(s), float(w), float(a)))
        for run, rs in rows.items():
            arr = np.array(rs, dtype=float)
            self.profile[run] = {"s": arr[:, 0], "weighted_clearance": arr[:, 1], "awareness": arr[:, 2]}

    # -- helpers -------------------------------------------------------------------------
    def config(self, name):
        for c in self.configurations:
            if c["name"] == name:
                return c
        return None

    def values(self, name, column, solved_only=True):
        """The finite values of a run column for one configuration's runs."""
        out = []
        for r in self.by_config.get(name, []):
            if solved_only and not r.get("solved"):
                continue
            v = _finite(r.get(column))
            if v is not None:
                out.append(v)
        return np.array(out, dtype=float)

    def budget(self):
        b = self.resolved.get("budget") or {}
        t = _finite(b.get("time")) if isinstance(b, dict) else None
        it = b.get("iterations") if isinstance(b, dict) else None
        if t is None and not b:
            # No budget in the resolved batch: OMPL's time limit (for batches written by another tool).
            t = _finite(self.experiment.get("timelimit"))
        parts = []
        if t:
            parts.append(f"{t:g} s")
        if it:
            parts.append(f"{int(it)} iterations")
        return (t or None), (" or ".join(parts) if parts else "budget unknown")

    def horizon(self):
        """The end of the common time grid: the time budget, else (an iteration budget) the
        last progress sample or planning time of any run."""
        t, _ = self.budget()
        last = max((float(np.nanmax(p["time"])) for p in self.progress.values() if len(p["time"])), default=0.0)
        last = max([last] + [float(r["time"]) for r in self.runs if r.get("time") is not None])
        if t:
            return t
        return last if last > 0 else 1.0
