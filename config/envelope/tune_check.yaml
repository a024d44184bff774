# The tuning envelope measured the way the evaluation envelope is (docs/results.md, "The robust
# term's amplitude on the tuning side"): tune.yaml's draws (seeds 500000..), its first 200 cases,
# flown 20 s after the last disturbance like eval.yaml. For choosing between settings without
# looking at the evaluation seeds; nothing is searched on it.
base: tune.yaml
name: tune_check
description: "tune.yaml's first 200 cases, 20 s after the last disturbance (as eval.yaml)"
cases: 200
classes:
  settle_window: 20
