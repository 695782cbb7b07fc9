# worlds/models/couch.yaml
# couch (back at +y): feet, base, two seat cushions, back and armrests.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: couch
class: couch
box: {min: [-0.900, -0.310, -0.005], max: [0.900, 0.600, 0.600]}
parts:
  - {box: {min: [-0.880, -0.290, -0.005], max: [-0.820, -0.230, 0.080]}}   # foot
  - {box: {min: [0.820, -0.290, -0.005], max: [0.880, -0.230, 0.080]}}   # foot
  - {box: {min: [-0.880, 0.520, -0.005], max: [-0.820, 0.580, 0.080]}}   # foot
  - {box: {min: [0.820, 0.520, -0.005], max: [0.880, 0.580, 0.080]}}   # foot
  - {box: {min: [-0.900, -0.310, 0.080], max: [0.900, 0.600, 0.250]}}   # base
  - {box: {min: [-0.750, -0.310, 0.250], max: [0.000, 0.400, 0.380]}}   # seat cushion
  - {box: {min: [0.000, -0.310, 0.250], max: [0.750, 0.400, 0.380]}}   # seat cushion
  - {box: {min: [-0.900, 0.400, 0.250], max: [0.900, 0.600, 0.600]}}   # back
  - {box: {min: [-0.900, -0.310, 0.250], max: [-0.750, 0.400, 0.520]}}   # armrest
  - {box: {min: [0.750, -0.310, 0.250], max: [0.900, 0.400, 0.520]}}   # armrest
