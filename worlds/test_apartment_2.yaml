# worlds/test_apartment_2.yaml
# One 7.7 x 5.7 m room (interior faces x +-3.85, y +-2.85; outer shell x +-4.0, y +-3.0).
# West wall: a door y -2.234..-1.334, 2.0 m high (gap + lintel), closed by a 4 cm door leaf: it leads outside,
# where the original's Gazebo ground plane went on for ever and an explorer would leave the apartment.
# East wall: two windows z 0.5..1.3.
name: test_apartment_2
description: A 7.7 x 5.7 m apartment room with a kitchenette (sink, stove), a table and chair, a couch and a TV on a TV table.
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-4.500, -3.500], max: [4.500, 3.500]}
walls:
  height: 2.5
  thickness: 0.15
  segments:
    # outer walls: interior faces x = +-3.85, y = +-2.85 (centre lines +-3.925 / +-2.925)
    - {from: [-3.925, -2.925], to: [3.925, -2.925]}   # south wall
    - {from: [3.925, 2.925], to: [-3.925, 2.925]}   # north wall
    - {from: [-3.925, 2.925], to: [-3.925, -1.259]}   # west wall, north of the door
    - {from: [-3.925, -2.309], to: [-3.925, -2.925]}   # west wall, south of the door (door y -2.234..-1.334)
    - {from: [3.925, -2.925], to: [3.925, -1.621]}   # east wall, south end
    - {from: [3.925, -1.471], to: [3.925, -0.821], z: [0.000, 0.500]}   # east wall below window 1 (y -1.546..-0.746)
    - {from: [3.925, -1.471], to: [3.925, -0.821], z: [1.300, 2.500]}   # east wall above window 1
    - {from: [3.925, -0.671], to: [3.925, 0.737]}   # east wall between the windows
    - {from: [3.925, 0.887], to: [3.925, 1.537], z: [0.000, 0.500]}   # east wall below window 2 (y 0.812..1.612)
    - {from: [3.925, 0.887], to: [3.925, 1.537], z: [1.300, 2.500]}   # east wall above window 2
    - {from: [3.925, 1.687], to: [3.925, 2.925]}   # east wall, north end
  boxes:
    - {min: [-4.000, -2.234, 2.000], max: [-3.850, -1.334, 2.500]}   # lintel over the west door
    - {min: [-3.945, -2.234, 0.000], max: [-3.905, -1.334, 2.000]}   # the west door's leaf, closed
objects:
  - {id: 1, name: ta2_sink, model: sink, pose: [1.5323, 2.204468, 0.0, 0.0]}
  - {id: 2, name: ta2_burner_stove, model: burner_stove, pose: [2.868422, 2.20505, 0.0, 0.0]}
  - {id: 3, name: ta2_table_ikea_bjursta, model: table_ikea_bjursta, pose: [1.77236080355, -1.0, 0.0, 0.0]}
  - {id: 4, name: ta2_chair_ikea_borje, model: chair_ikea_borje, pose: [1.96993, 0.0, 0.0, 0.0]}
  - {id: 5, name: ta2_couch, model: couch, pose: [-1.171137, -0.050618, 0.0, -1.57]}
  - {id: 6, name: ta2_table_tv, model: table_tv, pose: [-3.507171, 0.0, 0.0, -1.57]}
  - {id: 7, name: ta2_tv_samsung, model: tv_samsung, pose: [-3.431988, 0.0, 0.576413, 1.57]}
