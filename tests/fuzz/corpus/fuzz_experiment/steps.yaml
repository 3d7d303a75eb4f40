sfx: 1
dataset: {root: data, classes: classes.csv}
preprocess:
  - orient: {merge_tolerance: 1e-5, outward: true}
  - stitch
  - fill-holes: {max_hole_edges: 50}
mappings: {f1: barycenter-distance}
measurings: {a: area}
distances: {m: matching}
descriptors: [{mapping: f1, measuring: a, distance: m}]
robustness:
  variants:
    noisy: {degrade: [noise: {sigma: 0.02, seed: 3}], preprocess: [orient]}
    flipped: {degrade: [flip-faces: {which: all}]}
  per_class: 2
  seed: 1
  descriptors: [f1/a/m]
