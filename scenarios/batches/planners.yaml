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
  # The planners' own paths (shortening: none): these claims are about the planners; issue 14's
  # shortening, which can also improve a path's cost, is measured by shortening.yaml.
  - {name: birrtstar, planner: birrtstar, threads: 2, shortening: none}
  - {name: rrtstar, planner: rrtstar, shortening: none}
  - {name: rrtstar-clearance, planner: rrtstar-clearance, shortening: none}
  - {name: bitrrt-clearance, planner: bitrrt-clearance, shortening: none}
  - {name: rrtconnect, planner: rrtconnect, shortening: none}
