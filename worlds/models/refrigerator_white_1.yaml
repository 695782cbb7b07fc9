# worlds/models/refrigerator_white_1.yaml
# refrigerator (doors at +y): body, freezer and fridge doors with handles (mesh starts at z 0.18).
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: refrigerator_white_1
class: refrigerator
box: {min: [-0.422, -0.554, 0.180], max: [0.289, 0.243, 1.866]}
parts:
  - {box: {min: [-0.422, -0.554, 0.180], max: [0.289, 0.213, 1.866]}}   # body
  - {box: {min: [-0.412, 0.213, 1.350], max: [0.279, 0.233, 1.856]}}   # freezer door
  - {box: {min: [-0.412, 0.213, 0.190], max: [0.279, 0.233, 1.340]}}   # fridge door
  - {box: {min: [0.230, 0.233, 1.400], max: [0.250, 0.243, 1.600]}}   # freezer handle
  - {box: {min: [0.230, 0.233, 0.900], max: [0.250, 0.243, 1.280]}}   # fridge handle
