# A few runs of each kind on iteration budgets, for CI (issue 11): detour.yaml (the paper's
# people and a balloon on its rod across the way; balloons.yaml's ring of balloons leaves
# most runs unsolved in so few iterations, RRT*'s up to 5000), BiRRTStar with both alpha
# sets, all features off and one off, OMPL's RRT* baseline, every solved plan simulated, the
# first sample of each configuration rendered.
# With threads: 1 and iteration budgets a run depends only on (scenario, configuration,
# seed): the same in any number of workers or shards.
name: smoke
scenarios: [../detour.yaml]
runs: 3
seed: 1
budget: {iterations: 300}
threads: 1
simulate: true
frames: {runs: [1], fps: 2, size: 160x120}
configurations:
  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3]}
  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7]}
  - {name: all-off, planner: birrtstar, disable: all}
  - {name: no-fast-estimation, planner: birrtstar, disable: [fast_estimation]}
  - {name: rrtstar, planner: rrtstar}
vary:
  - {human: alice, feet: {uniform: [[1.2, -0.7], [1.4, -0.5]]}, heading: {uniform: [2.9, 3.4]}}
  - {obstacle: balloon, position: {offset: {uniform: [[-0.03, -0.03, 0], [0.03, 0.03, 0]]}}}
