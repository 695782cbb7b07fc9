# worlds/models/shelf.yaml
# bookshelf (back at y = 0, open towards -y): two sides, top, back, five boards.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: shelf
class: shelf
box: {min: [-0.649, -0.487, 0.000], max: [0.649, 0.000, 2.004]}
parts:
  - {box: {min: [-0.649, -0.487, 0.000], max: [-0.629, 0.000, 2.004]}}   # side
  - {box: {min: [0.629, -0.487, 0.000], max: [0.649, 0.000, 2.004]}}   # side
  - {box: {min: [-0.629, -0.487, 1.984], max: [0.629, 0.000, 2.004]}}   # top
  - {box: {min: [-0.629, -0.015, 0.000], max: [0.629, 0.000, 1.984]}}   # back
  - {box: {min: [-0.629, -0.487, 0.000], max: [0.629, -0.015, 0.080]}}   # bottom board / plinth
  - {box: {min: [-0.629, -0.480, 0.460], max: [0.629, -0.015, 0.480]}}   # board
  - {box: {min: [-0.629, -0.480, 0.840], max: [0.629, -0.015, 0.860]}}   # board
  - {box: {min: [-0.629, -0.480, 1.220], max: [0.629, -0.015, 1.240]}}   # board
  - {box: {min: [-0.629, -0.480, 1.600], max: [0.629, -0.015, 1.620]}}   # board
