sfx: 1
dataset: {root: data, classes: classes.csv, max_per_clas: 3}
mappings:
  f3: {plugin: integral-geodesics, params: {sample: 8, geodesic: heet}}
measurings: {area: aera}
distances: {match: matching}
descriptors: [{mapping: f3, measuring: area, distance: match}]
