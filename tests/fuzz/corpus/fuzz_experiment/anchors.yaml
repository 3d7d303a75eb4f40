sfx: 1
dataset: &d {root: data, classes: classes.csv}
mappings: &m {f1: barycenter-distance, f2: bounding-sphere-distance}
measurings: {a: area, r: radius-avg}
distances: {m: matching}
descriptors:
  - &one {mapping: all, measuring: all, distance: m}
  - *one
