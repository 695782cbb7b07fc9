# worlds/models/table_tv.yaml
# low TV cabinet (back at -y): top, two sides, back panel, two shelves.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: table_tv
class: tv_table
box: {min: [-0.523, -0.222, 0.001], max: [0.581, 0.221, 0.571]}
parts:
  - {box: {min: [-0.523, -0.222, 0.541], max: [0.581, 0.221, 0.571]}}   # top
  - {box: {min: [-0.523, -0.222, 0.001], max: [-0.493, 0.221, 0.541]}}   # side
  - {box: {min: [0.551, -0.222, 0.001], max: [0.581, 0.221, 0.541]}}   # side
  - {box: {min: [-0.493, -0.222, 0.050], max: [0.551, -0.202, 0.541]}}   # back panel
  - {box: {min: [-0.493, -0.202, 0.050], max: [0.551, 0.211, 0.080]}}   # bottom shelf
  - {box: {min: [-0.493, -0.202, 0.290], max: [0.551, 0.211, 0.310]}}   # middle shelf
