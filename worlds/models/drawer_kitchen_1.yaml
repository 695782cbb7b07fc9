# worlds/models/drawer_kitchen_1.yaml
# kitchen base cabinet (front at -x): plinth, body, countertop, two doors and a drawer front.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: drawer_kitchen_1
class: kitchen_cabinet
box: {min: [-0.420, -0.520, 0.000], max: [0.420, 0.520, 0.920]}
parts:
  - {box: {min: [-0.380, -0.500, 0.000], max: [0.420, 0.500, 0.100]}}   # plinth
  - {box: {min: [-0.400, -0.520, 0.100], max: [0.420, 0.520, 0.880]}}   # body
  - {box: {min: [-0.420, -0.520, 0.880], max: [0.420, 0.520, 0.920]}}   # countertop
  - {box: {min: [-0.420, -0.510, 0.120], max: [-0.400, -0.005, 0.600]}}   # door
  - {box: {min: [-0.420, 0.005, 0.120], max: [-0.400, 0.510, 0.600]}}   # door
  - {box: {min: [-0.420, -0.510, 0.620], max: [-0.400, 0.510, 0.860]}}   # drawer front
