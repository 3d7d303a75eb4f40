# What cheaper geodesics cost in retrieval: f3 and f4 with the heat method (the defaults) beside
# the paper's edge-path distances, and f3 with 16 samples instead of 48, each with all 12
# measuring functions on all 400 SHREC 2007 Watertight models. bench/README.md tabulates the result
# (metrics.csv, every model a query) beside the time of each variant.
sfx: 1
name: shrec07-geodesic-variants
dataset:
  root: ../../../shared/datasets/shrec07-watertight
  classes: classes.csv
skeleton:
  levels: 15
cache:
  skeletal_graphs: false
mappings:
  f3-heat-48: integral-geodesic
  f3-edges-48: {plugin: integral-geodesic, params: {geodesic: dijkstra}}
  f3-heat-16: {plugin: integral-geodesic, params: {samples: 16}}
  f3-edges-16: {plugin: integral-geodesic, params: {geodesic: dijkstra, samples: 16}}
  f4-heat: curvature-geodesic
  f4-edges: {plugin: curvature-geodesic, params: {geodesic: dijkstra}}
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
output:
  dir: ../../results/shrec07-geodesic-variants
