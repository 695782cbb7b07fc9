# worlds/models/pc.yaml
# PC tower (front at -y): case on four feet, front bezel, drive bay.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: pc
class: computer
box: {min: [-0.113, -0.266, 0.000], max: [0.113, 0.255, 0.453]}
parts:
  - {box: {min: [-0.113, -0.250, 0.020], max: [0.113, 0.255, 0.453]}}   # case
  - {box: {min: [-0.105, -0.262, 0.030], max: [0.105, -0.250, 0.445]}}   # front bezel
  - {box: {min: [-0.080, -0.266, 0.340], max: [0.080, -0.262, 0.400]}}   # drive bay
  - {box: {min: [-0.110, -0.240, 0.000], max: [-0.070, -0.200, 0.020]}}   # foot
  - {box: {min: [0.070, -0.240, 0.000], max: [0.110, -0.200, 0.020]}}   # foot
  - {box: {min: [-0.110, 0.205, 0.000], max: [-0.070, 0.245, 0.020]}}   # foot
  - {box: {min: [0.070, 0.205, 0.000], max: [0.110, 0.245, 0.020]}}   # foot
