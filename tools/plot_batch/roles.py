"""The role of each configuration, read from what it is (planner, alpha, disabled
features, threads), never from its name.

- all on: BiRRTStar with no feature disabled.
- all off: BiRRTStar with every feature disabled.
- X off: BiRRTStar with exactly feature X disabled.
- alpha sets: the all-on configurations (one per alpha).
- baselines: configurations of another planner (OMPL's RRT* and the like).

Comparisons pair configurations that differ only in their disabled features: same planner,
alpha, threads per run, shortening and trajectory (the signature).
"""
from .data import FEATURES

OURS = "birrtstar"


def signature(c):
    return (c["planner"], tuple(c["alpha"]) if c["alpha"] else None, c.get("threads"),
            c.get("shortening"), c.get("trajectory"))


def describe(c):
    """A short description of a configuration from its content, for legends and tables."""
    if c["planner"] != OURS:
        return c["planner"] + execution(c)
    d = c["disable"]
    if not d:
        what = "all on"
    elif set(FEATURES) <= set(d):
        what = "all off"
    elif len(d) == 1:
        what = f"{d[0]} off"
    else:
        what = "off: " + ", ".join(d)
    a = f", alpha {c['alpha'][0]:g}/{c['alpha'][1]:g}" if c["alpha"] else ""
    return what + a + execution(c)


def execution(c):
    """The shortening and trajectory when not the defaults, for descriptions."""
    out = ""
    if c.get("shortening", "safe") != "safe":
        out += f", shortening {c['shortening']}"
    if c.get("trajectory", "time-optimal") != "time-optimal":
        out += f", {c['trajectory']}"
    return out


def is_all_on(c):
    return c["planner"] == OURS and not c["disable"]


def is_all_off(c):
    return c["planner"] == OURS and set(FEATURES) <= set(c["disable"])


def single_off(c):
    """The one disabled feature, or None."""
    if c["planner"] == OURS and len(c["disable"]) == 1 and c["disable"][0] in FEATURES:
        return c["disable"][0]
    return None


class Roles:
    def __init__(self, batch):
        confs = [c for c in batch.configurations if batch.by_config.get(c["name"])]
        self.configurations = confs
        self.all_on_candidates = [c for c in confs if is_all_on(c)]

        def siblings(on):
            sig = signature(on)
            offs = {}
            for c in confs:
                f = single_off(c)
                if f and signature(c) == sig and f not in offs:
                    offs[f] = c
            all_off = next((c for c in confs if is_all_off(c) and signature(c) == sig), None)
            return offs, all_off

        # The all-on configuration of the feature study: the one with the most siblings
        # (feature-off configurations and an all-off of the same signature); first in the
        # batch on a tie.
        best = None
        for on in self.all_on_candidates:
            offs, all_off = siblings(on)
            score = len(offs) + (1 if all_off else 0)
            if best is None or score > best[0]:
                best = (score, on, offs, all_off)
        if best:
            _, self.all_on, self.feature_off, self.all_off = best
        else:
            self.all_on, self.feature_off, self.all_off = None, {}, None
        if self.all_off is None:
            # An all-off of another signature still serves as F1 when it is the only one.
            offs = [c for c in confs if is_all_off(c)]
            self.all_off_other = offs[0] if offs else None
        else:
            self.all_off_other = None
        # Fig. 12: the alpha sets (all on, one per alpha) and the other planners.
        self.alpha_sets = []
        seen = set()
        for c in self.all_on_candidates:
            key = (tuple(c["alpha"]) if c["alpha"] else None)
            if key not in seen:
                seen.add(key)
                self.alpha_sets.append(c)
        self.baselines = [c for c in confs if c["planner"] != OURS]

    def feature_pair(self, feature, prefer_threads=None):
        """(on, off) configurations differing only in `feature`, preferring the given
        threads per run; None when the batch has no such pair."""
        pairs = []
        for on in self.all_on_candidates:
            for c in self.configurations:
                if single_off(c) == feature and signature(c) == signature(on):
                    pairs.append((on, c))
                    break
        if not pairs:
            return None
        if prefer_threads is not None:
            for p in pairs:
                if p[0].get("threads") == prefer_threads:
                    return p
        if self.all_on is not None:
            for p in pairs:
                if p[0] is self.all_on:
                    return p
        return pairs[0]
