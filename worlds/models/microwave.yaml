# worlds/models/microwave.yaml
# microwave oven (door at +y): body on feet, door window and control panel (estimated box).
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: microwave
class: microwave
box: {min: [-0.260, -0.180, 0.000], max: [0.260, 0.180, 0.310]}
parts:
  - {box: {min: [-0.260, -0.180, 0.010], max: [0.260, 0.170, 0.310]}}   # body
  - {box: {min: [-0.250, 0.170, 0.030], max: [0.120, 0.180, 0.290]}}   # door
  - {box: {min: [0.140, 0.170, 0.030], max: [0.250, 0.180, 0.290]}}   # control panel
  - {box: {min: [-0.230, -0.150, 0.000], max: [-0.190, -0.110, 0.010]}}   # foot
  - {box: {min: [0.190, -0.150, 0.000], max: [0.230, -0.110, 0.010]}}   # foot
  - {box: {min: [-0.230, 0.110, 0.000], max: [-0.190, 0.150, 0.010]}}   # foot
  - {box: {min: [0.190, 0.110, 0.000], max: [0.230, 0.150, 0.010]}}   # foot
