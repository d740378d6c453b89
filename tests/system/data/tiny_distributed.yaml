# Two short trials for the distributed-equals-embedded system test of `levyswarm experiment`.
name: tiny_distributed
description: system-test experiment, distributed vs embedded
kind: swarm
scenario: ../../../config/paper.yaml
strategies: [levy+apf]
robots: [3]
targets: [2]
trials: 2
first_seed: 21
max_time_s: 40
