# The paper's §7 database on SHREC 2007 Watertight: five classes of 20 (human, fourleg, glasses,
# cup, teddy) plus 20 manufactured distractors (4 each of mech, bearing, chair, table, plier),
# 15 levels, and the §7.4 training sweep on a 20-item training set (4 per class), selection by
# the area under the precision-recall curve, evaluation of the selected pair on the other models.
# Beyond the paper: spectral mapping functions (auto-diffusion, heat kernel signature) and the
# 1-Wasserstein distance as descriptors of their own, and fused descriptors of all of them; the
# sweep itself stays the paper's (its four mappings, the matching distance).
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
  adf-0.25: {plugin: auto-diffusion, params: {t: 0.25}}
  adf-0.5: {plugin: auto-diffusion, params: {t: 0.5}}
  adf-1: {plugin: auto-diffusion, params: {t: 1}}
  adf-2: {plugin: auto-diffusion, params: {t: 2}}
  adf-4: {plugin: auto-diffusion, params: {t: 4}}
  adf-8: {plugin: auto-diffusion, params: {t: 8}}
  hks-0.25: {plugin: heat-kernel-signature, params: {t: 0.25}}
  hks-1: {plugin: heat-kernel-signature, params: {t: 1}}
  hks-4: {plugin: heat-kernel-signature, params: {t: 4}}
  le-1: {plugin: laplace-eigenfunction, params: {k: 1}}
  le-2: {plugin: laplace-eigenfunction, params: {k: 2}}
  le-3: {plugin: laplace-eigenfunction, params: {k: 3}}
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
  w1: {plugin: wasserstein, params: {p: 1}}
  w2: {plugin: wasserstein, params: {p: 2}}
descriptors:
  - {mapping: [adf-0.25, adf-0.5, adf-1, adf-2, adf-4, adf-8, hks-0.25, hks-1, hks-4, le-1, le-2, le-3],
     measuring: all, distance: [match, w1, w2]}
  - {mapping: [f1, f2, f3, f4], measuring: all, distance: [w1, w2]}
sweep:
  mappings: [f1, f2, f3, f4]
  measurings: all
  distance: match
  training: {per_class: 4, seed: 2008}
  criterion: pr_area
  top_k: 5
fusion:
  # Beyond the paper (its §8.2): every size-function descriptor, each matrix replaced by its
  # per-query ranks, with equal and with learned weights; and the sweep's top 3.
  all-size-functions: {members: size-functions, normalize: rank, weights: equal}
  all-size-functions-learned: {members: size-functions, normalize: rank, weights: learned}
  top3-learned: {members: {top: 3}, normalize: rank, weights: learned}
evaluation:
  recall_at: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 119]
output:
  dir: ../../results/paper-database-120
