# worlds/rococolab.yaml
# One 6 x 9 m lab (interior faces from the reference slice) with a closed recess in the west wall.
name: rococolab
description: A 6 x 9 m lab with nine shared desks, books, two drawers, two shelves and a PC under a desk.
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-1.814, -5.254], max: [5.986, 5.046]}
walls:
  height: 2.5
  thickness: 0.15
  segments:
    # one room, interior x[-0.664, 5.336] x y[-4.604, 4.396]; closed west recess x[-1.164,-0.664] x y[-0.604,0.596]
    - {from: [-0.739, -4.679], to: [5.411, -4.679]}   # south wall
    - {from: [5.411, -4.679], to: [5.411, 4.471]}   # east wall
    - {from: [5.411, 4.471], to: [-0.739, 4.471]}   # north wall
    - {from: [-0.739, 4.471], to: [-0.739, 0.671]}   # west wall, north of the recess
    - {from: [-0.739, 0.671], to: [-1.239, 0.671]}   # recess, north side
    - {from: [-1.239, 0.671], to: [-1.239, -0.679]}   # recess, back wall
    - {from: [-1.239, -0.679], to: [-0.739, -0.679]}   # recess, south side
    - {from: [-0.739, -0.679], to: [-0.739, -4.679]}   # west wall, south of the recess
objects:
  - {id: 1, name: rococolab_desk_shared, model: desk_shared, pose: [4.49, -4.15, 0.0, 1.57]}
  - {id: 2, name: rococolab_desk_shared_0, model: desk_shared, pose: [3.07, -4.15, 0.0, 1.57]}
  - {id: 3, name: rococolab_desk_shared_1, model: desk_shared, pose: [4.58, -1.21, 0.0, 1.57]}
  - {id: 4, name: rococolab_desk_shared_2, model: desk_shared, pose: [0.07, -4.15, 0.0, 1.57]}
  - {id: 5, name: rococolab_desk_shared_3, model: desk_shared, pose: [1.54, -4.13, 0.0, 1.57]}
  - {id: 6, name: rococolab_desk_shared_4, model: desk_shared, pose: [3.17, -1.21, 0.0, 1.57]}
  - {id: 7, name: rococolab_desk_shared_5, model: desk_shared, pose: [1.76, -1.21, 0.0, 1.57]}
  - {id: 8, name: rococolab_desk_shared_6, model: desk_shared, pose: [-0.15, 3.67, 0.0, 0.0]}
  - {id: 9, name: rococolab_desk_shared_7, model: desk_shared, pose: [-0.14, 2.24, 0.0, 0.0]}
  - {id: 10, name: rococolab_books, model: books, pose: [3.5, -4.06, 0.76, 0.5]}
  - {id: 11, name: rococolab_books_0, model: books, pose: [1.62, -1.2, 0.76, 1.0]}
  - {id: 12, name: rococolab_books_1, model: books, pose: [-0.25, 2.45, 0.76, 0.8]}
  - {id: 13, name: rococolab_drawer, model: drawer, pose: [-0.44, -2.16, 0.0, 1.6]}
  - {id: 14, name: rococolab_drawer_0, model: drawer, pose: [2.44, 4.13, 0.0, 0.0]}
  - {id: 15, name: rococolab_shelf, model: shelf, pose: [5.18, 3.62, 0.0, -1.57]}
  - {id: 16, name: rococolab_shelf_0, model: shelf, pose: [5.14, 2.07, 0.0, -1.54]}
  - {id: 17, name: rococolab_pc, model: pc, pose: [0.21, 3.31, 0.0, 1.57]}
