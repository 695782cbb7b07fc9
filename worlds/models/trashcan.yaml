# worlds/models/trashcan.yaml
# pedal bin: body, lid, pedal at -y.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: trashcan
class: trashcan
box: {min: [-0.193, -0.116, -0.003], max: [0.193, 0.143, 0.464]}
parts:
  - {box: {min: [-0.180, -0.105, -0.003], max: [0.180, 0.130, 0.440]}}   # body
  - {box: {min: [-0.193, -0.112, 0.440], max: [0.193, 0.143, 0.464]}}   # lid
  - {box: {min: [-0.050, -0.116, 0.010], max: [0.050, -0.105, 0.040]}}   # pedal
