# Issue 14's targets on the balloons scenario: 30 seeds, 1 s of planning each.
#  - birrtstar-raw: BiRRTStar's path as it is, executed rest to rest (the harness before issue 14);
#  - birrtstar: the defaults, the safety-preserving shortening and the time-optimal trajectory
#    along blends checked with the planner's clearance;
#  - rrtconnect-simplified: RRTConnect and OMPL's PathSimplifier::simplifyMax (as MoveIt
#    runs it), executed with the same trajectory: the baseline the length and time targets
#    are measured against.
# safeplan batch scenarios/batches/shortening.yaml --out results/batches/shortening, then
# tools/plot-batch results/batches/shortening and tools/shortening-claims results/batches/shortening.
name: shortening
scenarios: [../balloons.yaml]
runs: 30
seed: 1
budget: {time: 1.0}
threads: 1
simulate: true
frames: {runs: [1], fps: 10, size: 640x480}
configurations:
  - {name: birrtstar-raw, planner: birrtstar, shortening: none, trajectory: rest-to-rest}
  - {name: birrtstar, planner: birrtstar}
  - {name: rrtconnect-simplified, planner: rrtconnect, shortening: ompl-simplify-max}
