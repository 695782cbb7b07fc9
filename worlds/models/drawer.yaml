# worlds/models/drawer.yaml
# low chest of drawers (front at -y): plinth, body, top, three drawer fronts with handles.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: drawer
class: drawer
box: {min: [-0.601, -0.195, 0.000], max: [0.600, 0.182, 0.665]}
parts:
  - {box: {min: [-0.580, -0.170, 0.000], max: [0.580, 0.160, 0.050]}}   # plinth
  - {box: {min: [-0.601, -0.180, 0.050], max: [0.600, 0.182, 0.645]}}   # body
  - {box: {min: [-0.601, -0.185, 0.645], max: [0.600, 0.182, 0.665]}}   # top
  - {box: {min: [-0.580, -0.190, 0.070], max: [0.580, -0.180, 0.250]}}   # drawer front
  - {box: {min: [-0.580, -0.190, 0.270], max: [0.580, -0.180, 0.450]}}   # drawer front
  - {box: {min: [-0.580, -0.190, 0.470], max: [0.580, -0.180, 0.630]}}   # drawer front
  - {box: {min: [-0.100, -0.195, 0.150], max: [0.100, -0.190, 0.170]}}   # handle
  - {box: {min: [-0.100, -0.195, 0.350], max: [0.100, -0.190, 0.370]}}   # handle
  - {box: {min: [-0.100, -0.195, 0.540], max: [0.100, -0.190, 0.560]}}   # handle
