# TUNING envelope with corners (issue 11; never report results on it): tune.yaml (same seeds
# 500000.., same draws), and two kinds of corner case (docs/eval.md, "Corners"):
#   - every 4th case a partial DELAY corner: 70 % of the way from its draw towards the slow,
#     late, light end (latencies, rotor lag, -20 % mass and inertia) at the lowest rate, 120 Hz.
#     Evaluation seed 48 (13 ms IMU, 23 ms command, 41 ms rotors, 19 % light) is at about
#     80 %, where no draw of tune.yaml's first 20 came; at 80 % the LQR falls in 2 of 24 cases;
#   - every 5th case a partial SWING corner: 70 % of the way towards the shortest cable, the
#     heaviest payload and the lightest vehicle, the fastest pendulum with the largest mass
#     ratio, where a swing that is not damped grows slowly (evaluation seed 7: 0.31 m, 0.31 kg,
#     a vehicle 19 % light);
#   - a 12 s window after the last disturbance (tune.yaml: 6 s), so that such a growth costs.
# At the full delay corner (corners.yaml) every tuned law falls: it is not put into a search.
base: tune.yaml
name: tune_corners
description: "tune.yaml, every 4th case 70 % of the way to the delay corner, every 5th 70 % of the way to the swing corner, 12 s after the last disturbance"
corner_every: 4
corner_depth: 0.7
swing_corner_every: 5
classes:
  settle_window: 12
