# worlds/models/chair_foldable.yaml
# folding chair (front at -y): four legs, seat, back posts, back panel, side bars.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: chair_foldable
class: chair
box: {min: [-0.272, -0.275, 0.001], max: [0.272, 0.294, 0.904]}
parts:
  - {box: {min: [-0.272, -0.275, 0.001], max: [-0.247, -0.250, 0.450]}}   # front leg
  - {box: {min: [0.247, -0.275, 0.001], max: [0.272, -0.250, 0.450]}}   # front leg
  - {box: {min: [-0.272, 0.269, 0.001], max: [-0.247, 0.294, 0.904]}}   # back leg and post
  - {box: {min: [0.247, 0.269, 0.001], max: [0.272, 0.294, 0.904]}}   # back leg and post
  - {box: {min: [-0.247, -0.260, 0.430], max: [0.247, 0.250, 0.460]}}   # seat
  - {box: {min: [-0.247, 0.255, 0.650], max: [0.247, 0.280, 0.880]}}   # back panel
  - {box: {min: [-0.272, -0.250, 0.150], max: [-0.247, 0.269, 0.170]}}   # side bar
  - {box: {min: [0.247, -0.250, 0.150], max: [0.272, 0.269, 0.170]}}   # side bar
