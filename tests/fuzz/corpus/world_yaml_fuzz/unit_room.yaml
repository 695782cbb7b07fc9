# worlds/unit_room.yaml
name: fuzz
description: A 5 x 4 m room with a table, a chair and a partition hiding a box.
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-2.6, -2.1], max: [2.6, 2.1]}      # a slab from z = -0.05 to 0
walls:
  height: 2.5                                      # default for every segment
  thickness: 0.15                                  # default for every segment
  segments:                                        # wall centre lines in W
    - {from: [-2.575, -2.075], to: [2.575, -2.075]}
    - {from: [2.575, -2.075], to: [2.575, 2.075]}
    - {from: [2.575, 2.075], to: [-2.575, 2.075]}
    - {from: [-2.575, 2.075], to: [-2.575, -2.075]}
    - {from: [1.2, 0.3], to: [1.2, 2.0], thickness: 0.1, z: [0.0, 1.5]}   # a partition
  boxes:                                           # any other static box, in W
    - {min: [-0.1, 1.9, 2.0], max: [0.1, 2.0, 2.5]}
objects:
  - {id: 1, name: unit_table, model: table_ikea_bjursta, pose: [1.0, -1.0, 0.0, 0.0]}
  - {id: 2, name: unit_chair, model: chair_ikea_borje, pose: [-1.0, -1.2, 0.0, 1.57]}
  - {id: 3, name: unit_boxes, model: boxes, pose: [2.0, 1.3, 0.0, 0.0], class: box}
camera: {width_px: 640, height_px: 480}            # optional, any key of the camera model
