# worlds/models/sofa_large_1.yaml
# large three-seat sofa (front at +y): feet, base, three cushions, back at -y, armrests.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: sofa_large_1
class: sofa
box: {min: [-1.195, -0.445, 0.000], max: [1.195, 0.445, 0.890]}
parts:
  - {box: {min: [-1.150, -0.400, 0.000], max: [-1.090, -0.340, 0.080]}}   # foot
  - {box: {min: [1.090, -0.400, 0.000], max: [1.150, -0.340, 0.080]}}   # foot
  - {box: {min: [-1.150, 0.340, 0.000], max: [-1.090, 0.400, 0.080]}}   # foot
  - {box: {min: [1.090, 0.340, 0.000], max: [1.150, 0.400, 0.080]}}   # foot
  - {box: {min: [-1.195, -0.445, 0.080], max: [1.195, 0.445, 0.420]}}   # base
  - {box: {min: [-1.000, -0.200, 0.420], max: [-0.334, 0.445, 0.520]}}   # seat cushion
  - {box: {min: [-0.334, -0.200, 0.420], max: [0.333, 0.445, 0.520]}}   # seat cushion
  - {box: {min: [0.333, -0.200, 0.420], max: [1.000, 0.445, 0.520]}}   # seat cushion
  - {box: {min: [-1.195, -0.445, 0.420], max: [1.195, -0.200, 0.890]}}   # back
  - {box: {min: [-1.195, -0.200, 0.420], max: [-1.000, 0.445, 0.680]}}   # armrest
  - {box: {min: [1.000, -0.200, 0.420], max: [1.195, 0.445, 0.680]}}   # armrest
