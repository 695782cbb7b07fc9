# worlds/models/chair_ikea_borje.yaml
# wooden chair (front at -y): four legs, seat, back legs rising into a tall back.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: chair_ikea_borje
class: chair
box: {min: [-0.177, -0.281, 0.000], max: [0.183, 0.214, 0.995]}
parts:
  - {box: {min: [-0.177, -0.281, 0.000], max: [-0.137, -0.241, 0.450]}}   # front leg
  - {box: {min: [0.143, -0.281, 0.000], max: [0.183, -0.241, 0.450]}}   # front leg
  - {box: {min: [-0.177, 0.174, 0.000], max: [-0.137, 0.214, 0.995]}}   # back leg and post
  - {box: {min: [0.143, 0.174, 0.000], max: [0.183, 0.214, 0.995]}}   # back leg and post
  - {box: {min: [-0.177, -0.281, 0.450], max: [0.183, 0.214, 0.490]}}   # seat
  - {box: {min: [-0.137, 0.184, 0.600], max: [0.143, 0.204, 0.960]}}   # back panel
  - {box: {min: [-0.137, -0.271, 0.200], max: [0.143, -0.251, 0.230]}}   # front stretcher
