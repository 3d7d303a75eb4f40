# Beyond the paper's §8.1 limitation (manifold meshes only): the 120-model database degraded the
# ways real files are broken — holes, extra shells, polygon soups with flipped faces, point clouds
# — then repaired by `preprocess` steps, and retrieved against the clean originals. robustness.csv
# puts each variant's retrieval scores beside the clean scores of the same queries.
sfx: 1
name: shrec-degraded
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
  include_classes: [human, fourleg, glasses, cup, teddy]
  distractors: {classes: [mech, bearing, chair, table, plier], per_class: 4}
mappings:
  f1: barycenter-distance
  f3: integral-geodesic
measurings:
  area: area
  radius-min: radius-min
distances:
  match: matching
descriptors:
  - {mapping: [f1, f3], measuring: all, distance: match}
robustness:
  per_class: 8
  seed: 2008
  variants:
    holes-small:
      degrade: [{punch-holes: {count: 3, min_radius: 0.005, max_radius: 0.02}}]
      preprocess: [fill-holes]
    holes-large:
      degrade: [{punch-holes: {count: 3, min_radius: 0.03, max_radius: 0.06}}]
      preprocess: [{fill-holes: {max_hole_diameter: 0.5}}]   # the default 0.25 leaves ~1 in 13 such holes open
    shells:
      degrade: [{split-components: {count: 2}}]
      preprocess: [{components: {policy: largest}}]
    shells-merged:   # the same debris kept and bridged to the model: shows why `largest` suits debris
      degrade: [{split-components: {count: 2, distance: 0.05}}]
      preprocess: [{components: {policy: merge-by-hull, max_gap: 0.5}}]   # shells sit 0.05 from the box, farther from the surface
    soup:
      degrade: [{flip-faces: {fraction: 0.3}}, {to-soup: {duplicate_fraction: 0.05}}]
      preprocess: [orient]
    point-cloud:
      degrade: [{sample-points: {count: 20000}}]
      preprocess: [from-points]
output:
  dir: ../../results/shrec-degraded
