# worlds/models/rack_coat.yaml
# coat rack: cross foot with a hub, vertical pole, knob, four hooks.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: rack_coat
class: coat_rack
box: {min: [-0.169, -0.169, 0.000], max: [0.170, 0.170, 1.870]}
parts:
  - {box: {min: [-0.169, -0.015, 0.000], max: [0.170, 0.015, 0.030]}}   # foot, x arm
  - {box: {min: [-0.015, -0.169, 0.000], max: [0.015, 0.170, 0.030]}}   # foot, y arm
  - {cylinder: {centre: [0.000, 0.000], radius: 0.040, z: [0.000, 0.080]}}   # hub
  - {cylinder: {centre: [0.000, 0.000], radius: 0.020, z: [0.080, 1.800]}}   # pole
  - {cylinder: {centre: [0.000, 0.000], radius: 0.030, z: [1.800, 1.870]}}   # knob
  - {box: {min: [0.020, -0.010, 1.650], max: [0.150, 0.010, 1.690]}}   # hook
  - {box: {min: [-0.150, -0.010, 1.650], max: [-0.020, 0.010, 1.690]}}   # hook
  - {box: {min: [-0.010, 0.020, 1.600], max: [0.010, 0.150, 1.640]}}   # hook
  - {box: {min: [-0.010, -0.150, 1.600], max: [0.010, -0.020, 1.640]}}   # hook
