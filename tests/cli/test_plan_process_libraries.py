#!/usr/bin/env python3
"""A plan process loads only what planning needs (issue 11: planning starts within 30 ms of exec).

Bullet and OSMesa live in modules that the first PhysicsWorld and the first Renderer dlopen();
linking either into the executable again would put its dynamic loading back on every start
(about 3 ms for Bullet, 80 ms for OSMesa and LLVM). Checked two ways: the executable's
DT_NEEDED entries name neither, and `plan` succeeds with both modules pointed at a path that
does not exist (so it never loads them), while `simulate` with the physics module so pointed
fails with one line naming it.
"""
import argparse
import os
import subprocess
import sys
import tempfile

FORBIDDEN = ("libBullet", "libLinearMath", "libOSMesa", "libGL", "libGLU", "libLLVM")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--safeplan", required=True)
    ap.add_argument("--scenario", required=True)
    a = ap.parse_args()

    dynamic = subprocess.run(["readelf", "-d", a.safeplan], capture_output=True, text=True, check=True).stdout
    needed = [line.split("[", 1)[1].rstrip("]") for line in dynamic.splitlines() if "(NEEDED)" in line]
    if not needed:
        fail("readelf found no NEEDED entries in " + a.safeplan)
    bad = [lib for lib in needed if lib.startswith(FORBIDDEN)]
    if bad:
        fail(f"{a.safeplan} links {', '.join(bad)}: those belong in their dlopen()ed modules")

    env = dict(os.environ, SAFEPLAN_PHYSICS_MODULE="/nonexistent/physics.so",
               SAFEPLAN_RENDER_MODULE="/nonexistent/render.so")
    with tempfile.TemporaryDirectory() as tmp:
        plan = os.path.join(tmp, "PLAN.json")
        r = subprocess.run([a.safeplan, "plan", a.scenario, "--iterations", "200", "--threads", "1", "--out", plan],
                           env=env, capture_output=True, text=True)
        if r.returncode != 0 or not os.path.isfile(plan):
            fail(f"plan without the modules exited {r.returncode}: {r.stderr.strip()}")
        sim = os.path.join(tmp, "SIM.json")
        r = subprocess.run([a.safeplan, "simulate", a.scenario, "--plan", plan, "--out", sim], env=env,
                           capture_output=True, text=True)
        if r.returncode == 0 or os.path.exists(sim):
            fail("simulate ran without the physics module")
        lines = r.stderr.strip().splitlines()
        if len(lines) != 1 or "/nonexistent/physics.so" not in lines[0]:
            fail("simulate without the physics module should say so in one line naming it, said: " + r.stderr.strip())
    print(f"ok: {len(needed)} libraries, none of {', '.join(FORBIDDEN)}; plan never loads the modules")


if __name__ == "__main__":
    main()
