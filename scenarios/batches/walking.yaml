# People walking across the workspace (issue 11): scenarios/crossing.yaml, carol's walk
# shifted in place (her whole path 0.25 m nearer the robot to 0.1 m farther) and in time
# (she starts up to 5 s early, so that she may pass while the robot moves). The planner
# sees her where she is at t = 0; the simulation measures what really happened: minimum
# clearance per body part, time near people, contacts.
name: walking
scenarios: [../crossing.yaml]
runs: 50
seed: 1
# 2 s: on the balloons task (balloons.yaml's start, goal and balloons) BiRRTStar's first
# solution takes 0.2-0.5 s on this VM and OMPL's RRT* solved 2 of 4 seeds in 2 s; with 0.5 s
# most runs went unsolved.
budget: {time: 2.0}
threads: 2
simulate: true
frames: {runs: [1], fps: 10, size: 320x240}
configurations:
  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3]}
  - {name: alpha2, planner: birrtstar, alpha: [0.3, 0.7]}
  - {name: rrtstar, planner: rrtstar}
vary:
  - {human: carol, feet: {offset: {uniform: [[-0.25, 0.0], [0.1, 0.0]]}}, time: {offset: {uniform: [-5.0, 0.0]}}}
