# worlds/models/office_chair.yaml
# office chair (facing +y): cross base, gas column, seat, backrest at -y, armrests.
# Primitives in the model frame (metres); box = reference bounding box of the original model.
model: office_chair
class: office_chair
box: {min: [-0.289, -0.329, -0.001], max: [0.287, 0.300, 0.956]}
parts:
  - {box: {min: [-0.289, -0.025, -0.001], max: [0.287, 0.025, 0.060]}}   # base, x arm
  - {box: {min: [-0.025, -0.290, -0.001], max: [0.025, 0.290, 0.060]}}   # base, y arm
  - {cylinder: {centre: [0.000, 0.000], radius: 0.025, z: [0.060, 0.420]}}   # gas column
  - {box: {min: [-0.240, -0.220, 0.420], max: [0.240, 0.300, 0.500]}}   # seat
  - {box: {min: [-0.030, -0.300, 0.420], max: [0.030, -0.220, 0.580]}}   # back support
  - {box: {min: [-0.220, -0.329, 0.550], max: [0.220, -0.270, 0.956]}}   # backrest
  - {box: {min: [0.240, -0.020, 0.500], max: [0.280, 0.020, 0.620]}}   # armrest post
  - {box: {min: [-0.280, -0.020, 0.500], max: [-0.240, 0.020, 0.620]}}   # armrest post
  - {box: {min: [0.240, -0.150, 0.620], max: [0.287, 0.150, 0.650]}}   # armrest
  - {box: {min: [-0.289, -0.150, 0.620], max: [-0.240, 0.150, 0.650]}}   # armrest
