# worlds/models/monitor_pc.yaml
# PC monitor (screen across y): base plate, neck, thin panel with a rear housing.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: monitor_pc
class: monitor
box: {min: [-0.096, -0.288, 0.000], max: [0.096, 0.288, 0.326]}
parts:
  - {box: {min: [-0.096, -0.120, 0.000], max: [0.096, 0.120, 0.015]}}   # base plate
  - {box: {min: [0.010, -0.025, 0.015], max: [0.040, 0.025, 0.120]}}   # neck
  - {box: {min: [-0.020, -0.288, 0.060], max: [0.010, 0.288, 0.326]}}   # panel
  - {box: {min: [0.010, -0.150, 0.120], max: [0.040, 0.150, 0.280]}}   # rear housing
