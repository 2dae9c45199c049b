# The planner comparison (issue 4, paper §6.3.1) as a batch: the balloons scenario, 20
# seeds, 1 s each, BiRRTStar (C-Forest on 2 threads) against OMPL's RRTstar (path length),
# RRTstar and BiTRRT on the weighted clearance, and RRTConnect (first solution), every path
# scored with the same bi-objective cost. tools/run-experiment runs it.
name: planners
scenarios: [../balloons.yaml]
runs: 20
seed: 1
budget: {time: 1.0}
threads: 1
configurations:
  - {name: birrtstar, planner: birrtstar, threads: 2}
  - {name: rrtstar, planner: rrtstar}
  - {name: rrtstar-clearance, planner: rrtstar-clearance}
  - {name: bitrrt-clearance, planner: bitrrt-clearance}
  - {name: rrtconnect, planner: rrtconnect}
