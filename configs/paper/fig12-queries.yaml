# Paper Fig. 12: the same queries answered by different (mapping, measuring) pairs on the
# 120-model database — spatial pose (f1, bbox-pair-3), fatness (f1, area), pose-invariant
# (f3, radius-avg), four-limbed animals (f4, radius-max).
sfx: 1
name: paper-fig12
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
  include_classes: [human, fourleg, glasses, cup, teddy]
  distractors: {classes: [mech, bearing, chair, table, plier], per_class: 4}
mappings:
  f1: barycenter-distance
  f2: bounding-sphere-distance
  f3: integral-geodesic
  f4: curvature-geodesic
measurings:
  area: area
  radius-avg: radius-avg
  radius-max: radius-max
  bbox-pair-3: bbox-pair-3
distances:
  match: matching
descriptors:
  - {mapping: f1, measuring: bbox-pair-3, distance: match}
  - {mapping: f1, measuring: area, distance: match}
  - {mapping: f3, measuring: radius-avg, distance: match}
  - {mapping: f4, measuring: radius-max, distance: match}
output:
  dir: ../../results/paper-fig12
