# worlds/models/table_2person_1.yaml
# dining table for two: top on four corner legs joined by aprons.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: table_2person_1
class: table
box: {min: [-0.701, -0.454, -0.006], max: [0.691, 0.454, 0.901]}
parts:
  - {box: {min: [-0.701, -0.454, 0.861], max: [0.691, 0.454, 0.901]}}   # top
  - {box: {min: [-0.661, -0.414, -0.006], max: [-0.611, -0.364, 0.861]}}   # leg
  - {box: {min: [0.601, -0.414, -0.006], max: [0.651, -0.364, 0.861]}}   # leg
  - {box: {min: [-0.661, 0.364, -0.006], max: [-0.611, 0.414, 0.861]}}   # leg
  - {box: {min: [0.601, 0.364, -0.006], max: [0.651, 0.414, 0.861]}}   # leg
  - {box: {min: [-0.611, -0.404, 0.790], max: [0.601, -0.384, 0.861]}}   # apron
  - {box: {min: [-0.611, 0.384, 0.790], max: [0.601, 0.404, 0.861]}}   # apron
  - {box: {min: [-0.651, -0.364, 0.790], max: [-0.631, 0.364, 0.861]}}   # apron
  - {box: {min: [0.621, -0.364, 0.790], max: [0.641, 0.364, 0.861]}}   # apron
