# worlds/models/table_ikea_bjursta.yaml
# square table: top on four corner legs joined by aprons.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: table_ikea_bjursta
class: table
box: {min: [-0.450, -0.450, 0.020], max: [0.450, 0.450, 0.740]}
parts:
  - {box: {min: [-0.450, -0.450, 0.700], max: [0.450, 0.450, 0.740]}}   # top
  - {box: {min: [-0.430, -0.430, 0.020], max: [-0.380, -0.380, 0.700]}}   # leg
  - {box: {min: [0.380, -0.430, 0.020], max: [0.430, -0.380, 0.700]}}   # leg
  - {box: {min: [-0.430, 0.380, 0.020], max: [-0.380, 0.430, 0.700]}}   # leg
  - {box: {min: [0.380, 0.380, 0.020], max: [0.430, 0.430, 0.700]}}   # leg
  - {box: {min: [-0.380, -0.420, 0.620], max: [0.380, -0.400, 0.700]}}   # apron
  - {box: {min: [-0.380, 0.400, 0.620], max: [0.380, 0.420, 0.700]}}   # apron
  - {box: {min: [-0.420, -0.380, 0.620], max: [-0.400, 0.380, 0.700]}}   # apron
  - {box: {min: [0.400, -0.380, 0.620], max: [0.420, 0.380, 0.700]}}   # apron
