# anti_swing_no_gamma: the anti_swing gains with gamma held at 0 (the thesis' gamma ablation).
# Every key comes from the base setting; only use_gamma differs, so the ablation cannot drift
# from anti_swing when anti_swing is re-tuned (docs/config.md, "Base files").
base: anti_swing.yaml
anti_swing:
  use_gamma: false
