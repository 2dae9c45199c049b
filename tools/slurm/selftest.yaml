# tools/slurm/selftest's batch: small, and deterministic run for run (threads: 1 and an
# iteration budget, so a run depends only on its scenario, configuration and seed, not on
# which shard or worker ran it). Two configurations and a variation, so that the shards
# split both configurations and every run draws its own scene; simulated, so that the
# compared outcome covers the physics too. No frames: they would only add time. detour.yaml,
# where 200 iterations find a solution (balloons.yaml's ring takes about 1,000).
name: slurm-selftest
scenarios: [../../scenarios/detour.yaml]
runs: 3
seed: 11
budget: {iterations: 200}
threads: 1
simulate: true
configurations:
  - {name: alpha1, planner: birrtstar, alpha: [0.7, 0.3]}
  - {name: rrtstar, planner: rrtstar}
vary:
  - {human: alice, feet: {uniform: [[1.2, -0.7], [1.4, -0.5]]}, heading: {uniform: [2.9, 3.4]}}
