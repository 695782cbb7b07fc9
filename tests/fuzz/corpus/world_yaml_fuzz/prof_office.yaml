# worlds/prof_office.yaml
# One 6 x 3 m office (interior faces from the reference slice), a closed recess in the west wall and
# an oblique (trapezoid) bay in the east wall. The east wall's interior face is at x 5.497 instead of the slice's
# 5.493: moved 4 mm east because the desk_prof top reaches x 5.4961 at its reference pose (yaw 3.14).
name: fuzz
description: A 6 x 3 m professor office with two shelves, a shared desk with four office chairs and an L-shaped desk with two monitors.
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-1.657, -2.669], max: [7.043, 1.631]}
walls:
  height: 2.5
  thickness: 0.15
  segments:
    # one room, interior x[-0.507, 5.497] x y[-2.019, 0.981]; west recess x[-1.007,-0.507] x y[-0.519,0.681];
    # east bay: mouth y[-1.42, 0.38], back wall at x 6.393 (y -1.02..-0.02), oblique sides
    - {from: [-0.582, -2.094], to: [5.572, -2.094]}   # south wall
    - {from: [5.572, -2.094], to: [5.572, -1.495]}   # east wall, south of the bay
    - {from: [5.596, -1.458], to: [6.444, -1.079]}   # bay, oblique south side
    - {from: [6.468, -1.042], to: [6.468, 0.002]}   # bay, back wall
    - {from: [6.444, 0.039], to: [5.596, 0.418]}   # bay, oblique north side
    - {from: [5.572, 0.455], to: [5.572, 1.056]}   # east wall, north of the bay
    - {from: [5.572, 1.056], to: [-0.582, 1.056]}   # north wall
    - {from: [-0.582, 1.056], to: [-0.582, 0.756]}   # west wall, north of the recess
    - {from: [-0.582, 0.756], to: [-1.082, 0.756]}   # recess, north side
    - {from: [-1.082, 0.756], to: [-1.082, -0.594]}   # recess, back wall
    - {from: [-1.082, -0.594], to: [-0.582, -0.594]}   # recess, south side
    - {from: [-0.582, -0.594], to: [-0.582, -2.094]}   # west wall, south of the recess
objects:
  - {id: 1, name: prof_office_shelf, model: shelf, pose: [0.39, 0.98, 0.0, 0.0]}
  - {id: 2, name: prof_office_shelf_0, model: shelf, pose: [1.72, 0.98, 0.0, 0.0]}
  - {id: 3, name: prof_office_desk_shared, model: desk_shared, pose: [1.21, -1.31, 0.0, 0.0]}
  - {id: 4, name: prof_office_office_chair, model: office_chair, pose: [3.95, 0.4, 0.0, -1.48]}
  - {id: 5, name: prof_office_office_chair_0, model: office_chair, pose: [0.22, -0.99, 0.0, -1.64]}
  - {id: 6, name: prof_office_office_chair_1, model: office_chair, pose: [0.21, -1.72, 0.0, -1.55]}
  - {id: 7, name: prof_office_office_chair_2, model: office_chair, pose: [2.07, -1.06, 0.0, 1.35]}
  - {id: 8, name: prof_office_office_chair_3, model: office_chair, pose: [2.1, -1.7, 0.0, 1.44]}
  - {id: 9, name: prof_office_desk_prof, model: desk_prof, pose: [5.09, 0.27, 0.0, 3.14]}
  - {id: 10, name: prof_office_monitor_pc, model: monitor_pc, pose: [5.13, 0.6, 0.76, 0.47]}
  - {id: 11, name: prof_office_monitor_pc_0, model: monitor_pc, pose: [5.12, -0.17, 0.76, -0.38]}
  - {id: 12, name: prof_office_books, model: books, pose: [3.78, -0.62, 0.76, 0.1]}
