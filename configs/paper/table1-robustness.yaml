# Paper §7.2 and Table 1: identity and robustness on the 120-model database. Each query model gets
# a copy simplified to 10% of its vertices (the paper's Fig. 11) and a copy moved by noise far
# below the mesh resolution; each copy queries the clean models in place of its original.
# robustness.csv: identified (the original ranks first), closer_than_class (the copy is nearer its
# original than the original's nearest class-mate: Table 1's claim), and the retrieval scores of
# the copies beside the clean scores of the same queries.
sfx: 1
name: paper-table1-robustness
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
  include_classes: [human, fourleg, glasses, cup, teddy]
  distractors: {classes: [mech, bearing, chair, table, plier], per_class: 4}
skeleton:
  levels: 15
mappings:
  f1: barycenter-distance
  f3: integral-geodesic
measurings:
  area: area
  radius-min: radius-min
  bbox-pair-3: bbox-pair-3
distances:
  match: matching
descriptors:
  - {mapping: f3, measuring: area, distance: match}         # the paper's Fig. 11 pair
  - {mapping: f3, measuring: radius-min, distance: match}   # the pair its §7.4 sweep selects
  - {mapping: f1, measuring: [area, bbox-pair-3], distance: match}
robustness:
  variants:
    simplified-10: {degrade: [{simplify: {vertex_fraction: 0.1}}]}
    noise: {degrade: [{noise: {amplitude: 0.0005, seed: 1}}]}
output:
  dir: ../../results/paper-table1-robustness
