# worlds/models/sink.yaml
# sink cabinet (front at -y) with a basin sunk into the counter and a short faucet at the back.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: sink
class: sink
box: {min: [-0.363, -0.285, 0.000], max: [0.537, 0.305, 0.937]}
parts:
  - {box: {min: [-0.343, -0.265, 0.000], max: [0.517, 0.285, 0.080]}}   # plinth
  - {box: {min: [-0.363, -0.265, 0.080], max: [0.537, 0.305, 0.720]}}   # cabinet body, basin floor at 0.72
  - {box: {min: [-0.353, -0.285, 0.100], max: [0.527, -0.265, 0.700]}}   # cabinet doors
  - {box: {min: [-0.363, -0.285, 0.720], max: [0.537, -0.200, 0.870]}}   # counter / basin rim, front
  - {box: {min: [-0.363, 0.150, 0.720], max: [0.537, 0.305, 0.870]}}   # counter / basin rim, back
  - {box: {min: [-0.363, -0.200, 0.720], max: [-0.200, 0.150, 0.870]}}   # counter / basin rim, left
  - {box: {min: [0.350, -0.200, 0.720], max: [0.537, 0.150, 0.870]}}   # counter / basin rim, right
  - {cylinder: {centre: [0.075, 0.230], radius: 0.020, z: [0.870, 0.937]}}   # faucet column
  - {box: {min: [0.065, 0.110, 0.912], max: [0.085, 0.230, 0.937]}}   # faucet spout
