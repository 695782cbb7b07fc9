# worlds/models/burner_stove.yaml
# free-standing stove (front at -y): body, oven door with handle, four burners on top.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: burner_stove
class: stove
box: {min: [-0.440, -0.440, 0.000], max: [0.440, 0.440, 0.920]}
parts:
  - {box: {min: [-0.440, -0.420, 0.000], max: [0.440, 0.440, 0.900]}}   # body
  - {box: {min: [-0.400, -0.430, 0.100], max: [0.400, -0.420, 0.750]}}   # oven door
  - {box: {min: [-0.300, -0.440, 0.690], max: [0.300, -0.430, 0.720]}}   # door handle
  - {box: {min: [-0.400, -0.430, 0.780], max: [0.400, -0.420, 0.880]}}   # control panel
  - {cylinder: {centre: [-0.200, -0.180], radius: 0.090, z: [0.900, 0.920]}}   # burner front left
  - {cylinder: {centre: [0.200, -0.180], radius: 0.090, z: [0.900, 0.920]}}   # burner front right
  - {cylinder: {centre: [-0.200, 0.200], radius: 0.090, z: [0.900, 0.920]}}   # burner back left
  - {cylinder: {centre: [0.200, 0.200], radius: 0.090, z: [0.900, 0.920]}}   # burner back right
