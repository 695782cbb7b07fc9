# worlds/models/desk_shared.yaml
# desk: top on four legs set in 7 cm from the x edges and 4 cm from the y edges, aprons under the top; the y edges of the top carry 2 cm tongues on opposite halves so that desks placed in a row 1.39-1.41 m apart (phd_office) interlock instead of intersecting.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: desk_shared
class: desk
box: {min: [-0.405, -0.705, 0.002], max: [0.405, 0.705, 0.757]}
parts:
  - {box: {min: [-0.405, -0.685, 0.727], max: [0.405, 0.685, 0.757]}}   # top
  - {box: {min: [-0.405, 0.685, 0.727], max: [0.000, 0.705, 0.757]}}   # top, +y edge tongue (interlocks with a neighbour in a row)
  - {box: {min: [0.000, -0.705, 0.727], max: [0.405, -0.685, 0.757]}}   # top, -y edge tongue
  - {box: {min: [-0.335, -0.665, 0.002], max: [-0.285, -0.615, 0.727]}}   # leg
  - {box: {min: [0.285, -0.665, 0.002], max: [0.335, -0.615, 0.727]}}   # leg
  - {box: {min: [-0.335, 0.615, 0.002], max: [-0.285, 0.665, 0.727]}}   # leg
  - {box: {min: [0.285, 0.615, 0.002], max: [0.335, 0.665, 0.727]}}   # leg
  - {box: {min: [-0.335, -0.615, 0.667], max: [-0.285, 0.615, 0.727]}}   # apron
  - {box: {min: [0.285, -0.615, 0.667], max: [0.335, 0.615, 0.727]}}   # apron
  - {box: {min: [-0.285, -0.665, 0.667], max: [0.285, -0.615, 0.727]}}   # apron
  - {box: {min: [-0.285, 0.615, 0.667], max: [0.285, 0.665, 0.727]}}   # apron
