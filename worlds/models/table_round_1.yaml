# worlds/models/table_round_1.yaml
# round table: disc top on a central column with a cross foot.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: table_round_1
class: round_table
box: {min: [-0.907, -0.906, -0.006], max: [0.907, 0.907, 0.718]}
parts:
  - {cylinder: {centre: [0.000, 0.000], radius: 0.907, z: [0.688, 0.718]}}   # top (y min -0.907 vs reference -0.906)
  - {cylinder: {centre: [0.000, 0.000], radius: 0.050, z: [0.040, 0.688]}}   # column
  - {box: {min: [-0.350, -0.040, -0.006], max: [0.350, 0.040, 0.040]}}   # foot, x arm
  - {box: {min: [-0.040, -0.350, -0.006], max: [0.040, 0.350, 0.040]}}   # foot, y arm
