# Both arms as one 14-joint group (issue 12): a few runs of scenarios/both_arms.yaml on
# iteration budgets, for CI: BiRRTStar all on, with layer 2 off (Fig. 16's pair, the cost
# profile along both grippers' travel) and all off (F1 of Fig. 13); every solved plan
# simulated (both arms driven and measured), the first sample of each configuration
# rendered. As smoke.yaml: one thread and iteration budgets, so a run depends only on
# (scenario, configuration, seed).
# 300 iterations: with the complete Baxter model (grippers with fingers) none of the 6 runs
# solved in 150; in 300 all 6 do (first solutions by iteration ~160 and ~270), 10 s in all.
name: both-arms-smoke
scenarios: [../both_arms.yaml]
runs: 2
seed: 3
budget: {iterations: 300}
threads: 1
simulate: true
frames: {runs: [1], fps: 1, size: 120x90}
configurations:
  - {name: all-on, planner: birrtstar, alpha: [0.7, 0.3]}
  - {name: no-layer2, planner: birrtstar, alpha: [0.7, 0.3], disable: [layer2]}
  - {name: all-off, planner: birrtstar, disable: all}
vary:
  - {human: alice, feet: {uniform: [[1.2, -0.7], [1.4, -0.5]]}, heading: {uniform: [2.9, 3.4]}}
  - {obstacle: balloon_left, position: {offset: {uniform: [[-0.03, -0.03, 0], [0.03, 0.03, 0]]}}}
