# The full SHREC 2007 Watertight benchmark: 400 models, 20 classes, every mapping × measuring
# pair, trained on 2 models per class (40), evaluated on the other 360.
sfx: 1
name: shrec07-full-sweep
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
skeleton:
  levels: 15
cache:
  skeletal_graphs: false   # 1600 graphs would take ~600 MB for ~2 ms saved each; f and size functions are kept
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
  training: {per_class: 2, seed: 2007}
  criterion: pr_area
  top_k: 5
fusion:
  # Beyond the paper (its §8.2): every size-function descriptor, each matrix replaced by its
  # per-query ranks, equal weights; and the sweep's top 3 with weights learned on its training set.
  all-size-functions: {members: size-functions, normalize: rank, weights: equal}
  top3-learned: {members: {top: 3}, normalize: rank, weights: learned}
output:
  dir: ../../results/shrec07-full-sweep
