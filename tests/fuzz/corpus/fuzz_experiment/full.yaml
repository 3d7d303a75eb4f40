sfx: 1
name: full
plugin_paths: [../plugins]
dataset:
  root: data/demo
  classes: classes.csv
  include_classes: [human, cup]
  exclude_classes: spring
  max_per_class: 20
  distractors: {classes: [mech, chair], per_class: 4}
  max_faces: 5000000
  generate: {kind: synth, per_class: 6, seed: 1}
skeleton: {levels: 15, refine: true, max_refinement_rounds: 8}
mappings:
  f1: barycenter-distance
  f3: {plugin: integral-geodesic, params: {samples: 32, geodesic: heat}}
  f4: {plugin: curvature-geodesic, params: {scale: 0.25, threshold: 0.5}}
measurings:
  area: area
  rmin: radius-min
  every: {plugin: every-type, params: {n: -2, x: 1.5e3, flag: yes, label: "quoted", mode: slow}}
distances:
  match: matching
  w2: {plugin: wasserstein, params: {p: 2, internal_p: 0}}
descriptors:
  - {mapping: f3, measuring: rmin, distance: match}
  - {mapping: [f1, f3], measuring: all, distance: [match, w2]}
sweep:
  mappings: all
  measurings: [area, rmin]
  distance: [match, w2]
  training: {per_class: 4, seed: 1}
  criterion: pr_area
  top_k: 5
fusion:
  everything: {members: all, normalize: rank, weights: equal}
  top3: {members: {top: 3}, normalize: zscore, weights: learned}
  picked: {members: ["f3/*/match", f1/rmin/w2], normalize: mean}
evaluation: {recall_at: [10, 20, 30]}
output: {dir: results/demo, report: true, matrices: false, diagrams: true}
limits: {max_models: 100000, max_descriptors: 1000, max_matrix_entries: 400000000}
