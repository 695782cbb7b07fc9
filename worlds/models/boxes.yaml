# worlds/models/boxes.yaml
# a group of cardboard boxes, one stacked on another.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: boxes
class: boxes
box: {min: [-0.431, -0.466, 0.000], max: [0.398, 0.348, 0.375]}
parts:
  - {box: {min: [-0.431, -0.466, 0.000], max: [0.000, -0.050, 0.375]}}   # box
  - {box: {min: [0.000, -0.400, 0.000], max: [0.398, 0.000, 0.250]}}   # box
  - {box: {min: [-0.380, -0.050, 0.000], max: [0.050, 0.348, 0.300]}}   # box
  - {box: {min: [0.050, 0.000, 0.000], max: [0.398, 0.348, 0.200]}}   # box
  - {box: {min: [0.050, -0.350, 0.250], max: [0.350, -0.050, 0.360]}}   # box on top
