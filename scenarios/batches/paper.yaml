# The paper's validation in simulation (§6.3) as a batch (issue 11): 200 planning tasks of
# Baxter's right arm between the two balloons with two people in the workspace (Fig. 11),
# each plan executed in the physics harness.
#   §6.3.1, Fig. 12: BiRRTStar with alpha_1 = (0.7, 0.3) and alpha_2 = (0.3, 0.7) against
#                    OMPL's RRT* minimising path length.
#   §6.3.2, Figs. 13-16: alpha_1 with every feature on, all off, and each feature off in
#                    turn, with C-Forest over the machine's threads (the paper used 4; this
#                    machine has 2 cores), every plan 1 s.
#   Fig. 17: the rate of valid solutions over time for a single thread, anytime on and off.
#   Simulated: the configurations the simulation figures compare (alpha_1, alpha_2, RRT*,
#   all off); the others serve the planning figures only (and would add 0.6 s each).
# The g-score of every run and sample is taken against one fixed reference cost (Fig. 13's
# F): about the median of alpha1 on this scenario in 1 s (weighted clearance 0.083 m,
# awareness 0.858 rad over seeds 1-7; all-off solves none of those 7 in 1 s, so it has no
# median: its first solution takes 1.7 s at seed 1).
name: paper-6.3
scenarios: [../balloons.yaml]
runs: 200
seed: 1
budget: {time: 1.0}
threads: 2
simulate: true
frames: {runs: [1], fps: 10, size: 320x240}
reference: [0.08, 0.86]
configurations:
  # The planners' own paths (shortening: none): these claims are about the planners; issue 14's
  # shortening, which can also improve a path's cost, is measured by shortening.yaml.
  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3], shortening: none}
  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7], shortening: none}
  - {name: rrtstar, planner: rrtstar, shortening: none}
  - {name: all-off, planner: birrtstar, alpha: [0.7, 0.3], disable: all, shortening: none}
  - {name: no-rejection, planner: birrtstar, alpha: [0.7, 0.3], disable: [rejection], simulate: false, shortening: none}
  - {name: no-fast-estimation, planner: birrtstar, alpha: [0.7, 0.3], disable: [fast_estimation], simulate: false, shortening: none}
  - {name: no-local-biasing, planner: birrtstar, alpha: [0.7, 0.3], disable: [local_biasing], simulate: false, shortening: none}
  - {name: no-anytime, planner: birrtstar, alpha: [0.7, 0.3], disable: [anytime], simulate: false, shortening: none}
  - {name: no-layer2, planner: birrtstar, alpha: [0.7, 0.3], disable: [layer2], simulate: false, shortening: none}
  - {name: no-cforest, planner: birrtstar, alpha: [0.7, 0.3], disable: [cforest], simulate: false, shortening: none}
  - {name: no-pruning, planner: birrtstar, alpha: [0.7, 0.3], disable: [pruning], simulate: false, shortening: none}
  - {name: alpha1-1thread, planner: birrtstar, alpha: [0.7, 0.3], threads: 1, simulate: false, shortening: none}
  - {name: no-anytime-1thread, planner: birrtstar, alpha: [0.7, 0.3], disable: [anytime], threads: 1, simulate: false, shortening: none}
