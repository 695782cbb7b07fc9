# worlds/models/tv_samsung.yaml
# flat TV (screen facing -y): base plate, neck, thin panel with a rear housing.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: tv_samsung
class: tv
box: {min: [-0.498, -0.126, 0.000], max: [0.488, 0.119, 0.671]}
parts:
  - {box: {min: [-0.180, -0.126, 0.000], max: [0.170, 0.119, 0.020]}}   # base plate
  - {box: {min: [-0.030, 0.010, 0.020], max: [0.030, 0.050, 0.120]}}   # neck
  - {box: {min: [-0.498, -0.020, 0.080], max: [0.488, 0.020, 0.671]}}   # panel
  - {box: {min: [-0.300, 0.020, 0.200], max: [0.290, 0.060, 0.500]}}   # rear housing
