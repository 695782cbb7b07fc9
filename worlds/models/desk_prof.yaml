# worlds/models/desk_prof.yaml
# L-shaped desk: slab A x[-0.405,0.405] full depth, slab B x[0.405,1.498] y[0.505,1.205], on six legs set in from the edges, aprons under the tops.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: desk_prof
class: corner_desk
box: {min: [-0.405, -0.705, 0.002], max: [1.498, 1.205, 0.758]}
parts:
  - {box: {min: [-0.405, -0.705, 0.728], max: [0.405, 1.205, 0.758]}}   # top, slab A
  - {box: {min: [0.405, 0.505, 0.728], max: [1.498, 1.205, 0.758]}}   # top, slab B
  - {box: {min: [-0.335, -0.665, 0.002], max: [-0.285, -0.615, 0.728]}}   # leg
  - {box: {min: [0.285, -0.665, 0.002], max: [0.335, -0.615, 0.728]}}   # leg
  - {box: {min: [-0.335, 1.115, 0.002], max: [-0.285, 1.165, 0.728]}}   # leg
  - {box: {min: [0.285, 0.545, 0.002], max: [0.335, 0.595, 0.728]}}   # leg at the inner corner
  - {box: {min: [1.408, 0.545, 0.002], max: [1.458, 0.595, 0.728]}}   # leg
  - {box: {min: [1.408, 1.115, 0.002], max: [1.458, 1.165, 0.728]}}   # leg
  - {box: {min: [-0.335, -0.615, 0.668], max: [-0.285, 1.115, 0.728]}}   # apron
  - {box: {min: [0.285, -0.615, 0.668], max: [0.335, 0.545, 0.728]}}   # apron
  - {box: {min: [-0.285, 1.115, 0.668], max: [1.408, 1.165, 0.728]}}   # apron
  - {box: {min: [0.335, 0.545, 0.668], max: [1.408, 0.595, 0.728]}}   # apron
