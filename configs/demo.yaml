# The README's main command: the whole method on the project's own generated shapes.
# 6 classes (biped, fourleg, cup, glasses, teddy, part) × 6 models, generated on first use into
# data/demo; every mapping × measuring pair with the matching distance, a training sweep on 2
# models per class, the fusions of every descriptor and of the top 3, and the report (results/demo/report.html).
sfx: 1
name: demo
dataset:
  root: ../data/demo
  classes: classes.csv
  generate: {kind: synth, per_class: 6, seed: 1}
skeleton:
  levels: 15
mappings:
  f1: barycenter-distance
  f2: bounding-sphere-distance
  f3: integral-geodesic
  f4: curvature-geodesic
measurings:
  area: area
  radius-min: radius-min
  radius-max: radius-max
  radius-avg: radius-avg
  boundary-up-length: boundary-up-length
  boundary-down-length: boundary-down-length
  cone-up-area: cone-up-area
  cone-down-area: cone-down-area
  bbox-pair-1: bbox-pair-1
  bbox-pair-2: bbox-pair-2
  bbox-pair-3: bbox-pair-3
  mapping-value: mapping-value
distances:
  match: matching
sweep:
  mappings: all
  measurings: all
  distance: match
  training: {per_class: 2, seed: 1}
  criterion: pr_area
  top_k: 5
fusion:
  # Beyond the paper (its §8.2): every size-function descriptor, each matrix replaced by its
  # per-query ranks, equal weights; and the sweep's top 3 with weights learned on its training set.
  all-size-functions: {members: size-functions, normalize: rank, weights: equal}
  top3-learned: {members: {top: 3}, normalize: rank, weights: learned}
output:
  dir: ../results/demo
