# The paper's §7 database on SHREC 2007 Watertight: five classes of 20 (human, fourleg, glasses,
# cup, teddy) plus 20 manufactured distractors (4 each of mech, bearing, chair, table, plier),
# 15 levels, and the §7.4 training sweep on a 20-item training set (4 per class), selection by
# the area under the precision-recall curve, evaluation of the selected pair on the other models.
sfx: 1
name: paper-database-120
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
  include_classes: [human, fourleg, glasses, cup, teddy]
  distractors: {classes: [mech, bearing, chair, table, plier], per_class: 4}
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
  hausdorff: hausdorff
sweep:
  mappings: all
  measurings: all
  distance: match
  training: {per_class: 4, seed: 2008}
  criterion: pr_area
  top_k: 5
fusion:
  # Beyond the paper (its §8.2): every size-function descriptor, each matrix replaced by its
  # per-query ranks, equal weights; and the sweep's top 3 with weights learned on its training set.
  all-size-functions: {members: size-functions, normalize: rank, weights: equal}
  top3-learned: {members: {top: 3}, normalize: rank, weights: learned}
evaluation:
  recall_at: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 119]
output:
  dir: ../../results/paper-database-120
