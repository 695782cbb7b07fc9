# worlds/models/books.yaml
# five upright books side by side.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: books
class: books
box: {min: [-0.118, -0.102, 0.001], max: [0.121, 0.095, 0.364]}
parts:
  - {box: {min: [-0.118, -0.102, 0.001], max: [-0.072, 0.095, 0.310]}}   # book
  - {box: {min: [-0.072, -0.090, 0.001], max: [-0.026, 0.085, 0.364]}}   # book
  - {box: {min: [-0.026, -0.095, 0.001], max: [0.022, 0.080, 0.280]}}   # book
  - {box: {min: [0.022, -0.085, 0.001], max: [0.073, 0.090, 0.335]}}   # book
  - {box: {min: [0.073, -0.100, 0.001], max: [0.121, 0.070, 0.260]}}   # book
