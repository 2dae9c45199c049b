# The paper's §6.3 configurations (paper.yaml) on a scenario with room (issue 11):
# scenarios/detour.yaml, where one balloon stands between the start and the goal and the
# ends do not cap the path's cost in 1 s. (It was made when the old balloons.yaml's start and
# goal bounded every path's cost there; the new balloons.yaml's ends no longer do, but its
# narrow passage leaves few solutions to some configurations in 1 s, all-off among them.)
# This batch tells the scenario's part from the planner's. 30 runs per configuration
# (paper.yaml has 200). The reference cost was about the all-off median on detour.yaml in 1 s
# (0.084 m, 0.70 rad over seeds 1-7) before the fingers were covered at 3 mm; all-off now
# averages 0.133 m and 0.844 rad (this batch, results/batches/paper/claims.md). Any fixed
# reference serves F2/F1, a ratio of g-scores against the same reference.
name: paper-6.3-detour
scenarios: [../detour.yaml]
runs: 30
seed: 1
budget: {time: 1.0}
threads: 2
simulate: false
reference: [0.085, 0.70]
configurations:
  # The planners' own paths (shortening: none): these claims are about the planners; issue 14's
  # shortening, which can also improve a path's cost, is measured by shortening.yaml.
  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3], shortening: none}
  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7], shortening: none}
  - {name: rrtstar, planner: rrtstar, shortening: none}
  - {name: all-off, planner: birrtstar, alpha: [0.7, 0.3], disable: all, shortening: none}
  - {name: no-rejection, planner: birrtstar, alpha: [0.7, 0.3], disable: [rejection], shortening: none}
  - {name: no-fast-estimation, planner: birrtstar, alpha: [0.7, 0.3], disable: [fast_estimation], shortening: none}
  - {name: no-local-biasing, planner: birrtstar, alpha: [0.7, 0.3], disable: [local_biasing], shortening: none}
  - {name: no-anytime, planner: birrtstar, alpha: [0.7, 0.3], disable: [anytime], shortening: none}
  - {name: no-layer2, planner: birrtstar, alpha: [0.7, 0.3], disable: [layer2], shortening: none}
  - {name: no-cforest, planner: birrtstar, alpha: [0.7, 0.3], disable: [cforest], shortening: none}
  - {name: no-pruning, planner: birrtstar, alpha: [0.7, 0.3], disable: [pruning], shortening: none}
  - {name: alpha1-1thread, planner: birrtstar, alpha: [0.7, 0.3], threads: 1, shortening: none}
  - {name: no-anytime-1thread, planner: birrtstar, alpha: [0.7, 0.3], disable: [anytime], threads: 1, shortening: none}
