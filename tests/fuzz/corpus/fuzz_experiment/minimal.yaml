sfx: 1
dataset: {root: data, classes: classes.csv}
mappings: {f1: barycenter-distance}
measurings: {area: area}
distances: {match: matching}
descriptors:
  - {mapping: f1, measuring: area, distance: match}
