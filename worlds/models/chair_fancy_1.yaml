# worlds/models/chair_fancy_1.yaml
# upholstered dining chair (front at -y): four legs, seat with cushion, two back posts, back panel.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: chair_fancy_1
class: dining_chair
box: {min: [-0.274, -0.323, -0.006], max: [0.275, 0.341, 0.999]}
parts:
  - {box: {min: [-0.274, -0.303, -0.006], max: [-0.234, -0.263, 0.440]}}   # front leg
  - {box: {min: [0.235, -0.303, -0.006], max: [0.275, -0.263, 0.440]}}   # front leg
  - {box: {min: [-0.274, 0.250, -0.006], max: [-0.234, 0.290, 0.440]}}   # back leg
  - {box: {min: [0.235, 0.250, -0.006], max: [0.275, 0.290, 0.440]}}   # back leg
  - {box: {min: [-0.274, -0.323, 0.440], max: [0.275, 0.300, 0.490]}}   # seat
  - {box: {min: [-0.250, -0.300, 0.490], max: [0.250, 0.280, 0.520]}}   # seat cushion
  - {box: {min: [-0.254, 0.280, 0.440], max: [-0.214, 0.341, 0.999]}}   # back post
  - {box: {min: [0.215, 0.280, 0.440], max: [0.255, 0.341, 0.999]}}   # back post
  - {box: {min: [-0.214, 0.290, 0.560], max: [0.215, 0.330, 0.980]}}   # back panel
