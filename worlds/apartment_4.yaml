# worlds/apartment_4.yaml
# The used part of apartment_4 (kitchen, hall, living room; interior faces from the reference slice),
# closed to the south. Doors are full-height gaps.
name: apartment_4
description: Part of an apartment with a kitchen (table, chairs, cabinets, fridge, stove, sink), a hall and a living room (sofa, TV).
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-2.693, -9.653], max: [7.257, 6.597]}
walls:
  height: 2.5
  thickness: 0.15
  segments:
    # used part only: kitchen x[-1.043,2.957] x y[1.447,5.947], hall x[-1.043,2.957] x y[-1.203,1.297],
    # living room x[3.107,6.607] x y[-1.203,5.947]; the empty southern rooms are closed off by the south wall
    - {from: [-1.118, -1.278], to: [6.682, -1.278]}   # south wall (closes off the southern rooms)
    - {from: [6.682, -1.278], to: [6.682, 6.022]}   # east wall
    - {from: [6.682, 6.022], to: [-1.118, 6.022]}   # north wall
    - {from: [-1.118, 6.022], to: [-1.118, -1.278]}   # west wall
    - {from: [-1.118, 1.372], to: [0.582, 1.372]}   # hall/kitchen wall, west of the door (door x 0.657..1.657)
    - {from: [1.732, 1.372], to: [3.032, 1.372]}   # hall/kitchen wall, east of the door
    - {from: [3.032, -1.278], to: [3.032, -1.028]}   # hall/living wall, south of the opening (opening y -0.953..1.047)
    - {from: [3.032, 1.122], to: [3.032, 6.022]}   # hall-kitchen/living wall, north of the opening
objects:
  - {id: 1, name: apartment_4_table_2person_1, model: table_2person_1, pose: [0.21, 3.31, 0.0, 1.57]}
  - {id: 2, name: apartment_4_refrigerator_white_1, model: refrigerator_white_1, pose: [2.4, 2.0, -0.13, 1.57]}
  - {id: 3, name: apartment_4_chair_fancy_1, model: chair_fancy_1, pose: [0.22, 4.36, 0.0, 0.0]}
  - {id: 4, name: apartment_4_chair_fancy_1_0, model: chair_fancy_1, pose: [-0.59, 3.42, 0.0, 1.27]}
  - {id: 5, name: apartment_4_chair_fancy_1_1, model: chair_fancy_1, pose: [0.18, 2.19, 0.0, 2.47]}
  - {id: 6, name: apartment_4_drawer_kitchen_1, model: drawer_kitchen_1, pose: [2.45, 2.97, 0.0, 0.0]}
  - {id: 7, name: apartment_4_drawer_kitchen_1_0, model: drawer_kitchen_1, pose: [2.45, 5.17, 0.0, 0.0]}
  - {id: 8, name: apartment_4_microwave, model: microwave, pose: [2.31, 3.0, 0.92, 1.61]}
  - {id: 9, name: apartment_4_burner_stove, model: burner_stove, pose: [2.41, 4.0, 0.0, -1.57]}
  - {id: 10, name: apartment_4_sink, model: sink, pose: [1.38, 5.51, 0.0, 0.0]}
  - {id: 11, name: apartment_4_trashcan, model: trashcan, pose: [0.63, 5.66, 0.0, 0.0]}
  - {id: 12, name: apartment_4_chair_foldable, model: chair_foldable, pose: [5.13, -0.53, 0.0, -2.6]}
  - {id: 13, name: apartment_4_sofa_large_1, model: sofa_large_1, pose: [6.0, 1.4, 0.0, 1.57]}
  - {id: 14, name: apartment_4_table_round_1, model: table_round_1, pose: [4.92, 3.83, 0.0, 0.0]}
  - {id: 15, name: apartment_4_tv_samsung, model: tv_samsung, pose: [3.57, 1.82, 0.59, 1.7]}
  - {id: 16, name: apartment_4_table_tv, model: table_tv, pose: [3.5, 1.97, 0.0, -1.57]}
  - {id: 17, name: apartment_4_rack_coat, model: rack_coat, pose: [-0.78, 1.07, 0.0, 0.0]}
  - {id: 18, name: apartment_4_drawer, model: drawer, pose: [0.77, -0.93, 0.0, 3.14]}
