# Beyond the paper (its §8.2): the full SHREC 2007 Watertight benchmark (400 models, 20 classes)
# with the paper's four mapping functions and 12 spectral ones (auto-diffusion at six scales, the
# heat kernel signature at three, the first three Laplace eigenfunctions), the 12 measuring functions, the matching distance and the 1- and
# 2-Wasserstein distances; the §7.4 sweep over all of them, trained on 2 models per class; fused
# descriptors; and the whole-mesh baselines the paper compared with (D2, spherical harmonics)
# beside them, in the same run. Figures: README.md and docs/results.md.
sfx: 1
name: shrec07-fusion
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
skeleton:
  levels: 15
cache:
  skeletal_graphs: false   # 3600 graphs would take over 1 GB; f and size functions are kept
mappings:
  f1: barycenter-distance
  f2: bounding-sphere-distance
  f3: integral-geodesic
  f4: curvature-geodesic
  adf-0.25: {plugin: auto-diffusion, params: {t: 0.25, eigenpairs: 40}}
  adf-2: {plugin: auto-diffusion, params: {t: 2, eigenpairs: 40}}
  adf-8: {plugin: auto-diffusion, params: {t: 8, eigenpairs: 40}}
  adf-0.5: {plugin: auto-diffusion, params: {t: 0.5}}
  adf-1: {plugin: auto-diffusion, params: {t: 1}}
  adf-4: {plugin: auto-diffusion, params: {t: 4}}
  hks-0.25: {plugin: heat-kernel-signature, params: {t: 0.25}}
  hks-1: {plugin: heat-kernel-signature, params: {t: 1, eigenpairs: 40}}
  hks-4: {plugin: heat-kernel-signature, params: {t: 4}}
  le-1: {plugin: laplace-eigenfunction, params: {k: 1}}
  le-2: {plugin: laplace-eigenfunction, params: {k: 2}}
  le-3: {plugin: laplace-eigenfunction, params: {k: 3}}
  # Not adf-0.06 (100 eigenpairs): its fine-scale extrema give size functions of hundreds of
  # points, whose Wasserstein distances (Hera's auction beyond 400 points) cost minutes.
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
  w1: {plugin: wasserstein, params: {p: 1}}
  w2: {plugin: wasserstein, params: {p: 2}}
shape_descriptors:
  d2: d2
  spherical-harmonics: spherical-harmonics
sweep:
  mappings: all
  measurings: all
  distance: [match, w1, w2]
  shape_descriptors: all
  training: {per_class: 2, seed: 2007}
  criterion: pr_area
  top_k: 1000             # every descriptor scored on the test set too (D2 and SH beside the rest)
fusion:
  # Every size-function descriptor (16 x 12 x 3), each matrix replaced by its symmetrised
  # per-query ranks; equal weights, and weights learned on the training set.
  size-functions: {members: size-functions, normalize: rank, weights: equal}
  size-functions-learned: {members: size-functions, normalize: rank, weights: learned}
  size-functions-wasserstein: {members: ["*/*/w1", "*/*/w2"], normalize: rank, weights: equal}
  # The same with D2 and spherical harmonics among the members.
  everything: {members: all, normalize: rank, weights: equal}
output:
  dir: ../../results/shrec07-fusion
  diagrams: false          # 230k diagram files; the matrices and metrics are what this run is for
limits:
  max_matrix_entries: 100000000   # 578 descriptors x 400^2 = 92.5M
