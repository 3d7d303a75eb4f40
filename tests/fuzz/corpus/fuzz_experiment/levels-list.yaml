sfx: 1
dataset: {root: /abs/data, classes: psb.cla}
skeleton: {levels: [0.1, 0.25, 0.5, 0.9], refine: false}
mappings: {f2: bounding-sphere-distance}
measurings: {b1: bbox-pair-1, mv: mapping-value}
distances: {h: hausdorff}
sweep: {training: {models: [meshes/1.off.gz, meshes/2.off.gz]}, criterion: last_place}
