# worlds/phd_office.yaml
# One 8 x 6 m office (interior faces from the reference slice): a recess in the north wall, three oblique
# (trapezoid) bays in the south wall and a low partition between two rows of desks.
name: phd_office
description: An 8 x 6 m PhD office with eleven shared desks, a shelf, a drawer with a microwave and books, boxes and a coat rack.
spawn: {x: 0.0, y: 0.0, yaw: 0.0}
floor: {min: [-3.022, -6.830], max: [6.278, 1.870]}
walls:
  height: 2.5
  thickness: 0.15
  segments:
    # one room, interior x[-2.372, 5.628] x y[-5.28, 0.72]; north recess x[-0.572,0.628] x y[0.72,1.22];
    # three trapezoid bays in the south wall, mouths x[-1.83,-0.03], [0.78,2.58], [3.38,5.18], back walls at y -6.18
    - {from: [-2.447, -5.355], to: [-1.905, -5.355]}   # south wall, west end
    - {from: [-1.868, -5.379], to: [-1.489, -6.231]}   # bay 1, oblique west side
    - {from: [-1.452, -6.255], to: [-0.408, -6.255]}   # bay 1, back wall
    - {from: [-0.371, -6.231], to: [0.008, -5.379]}   # bay 1, oblique east side
    - {from: [0.045, -5.355], to: [0.705, -5.355]}   # south wall between bays 1 and 2
    - {from: [0.742, -5.379], to: [1.121, -6.231]}   # bay 2, oblique west side
    - {from: [1.158, -6.255], to: [2.202, -6.255]}   # bay 2, back wall
    - {from: [2.239, -6.231], to: [2.618, -5.379]}   # bay 2, oblique east side
    - {from: [2.655, -5.355], to: [3.305, -5.355]}   # south wall between bays 2 and 3
    - {from: [3.342, -5.379], to: [3.721, -6.231]}   # bay 3, oblique west side
    - {from: [3.758, -6.255], to: [4.802, -6.255]}   # bay 3, back wall
    - {from: [4.839, -6.231], to: [5.218, -5.379]}   # bay 3, oblique east side
    - {from: [5.255, -5.355], to: [5.703, -5.355]}   # south wall, east end
    - {from: [5.703, -5.355], to: [5.703, 0.795]}   # east wall
    - {from: [5.703, 0.795], to: [0.703, 0.795]}   # north wall, east of the recess
    - {from: [0.703, 0.795], to: [0.703, 1.295]}   # recess, east side
    - {from: [0.703, 1.295], to: [-0.647, 1.295]}   # recess, back wall
    - {from: [-0.647, 1.295], to: [-0.647, 0.795]}   # recess, west side
    - {from: [-0.647, 0.795], to: [-2.447, 0.795]}   # north wall, west of the recess
    - {from: [-2.447, 0.795], to: [-2.447, -5.355]}   # west wall
    # low interior partition x[0.518,0.628] x y[-5.28,-1.08]: 0.72 m high, so that the tops of the desks
    # at x 0.97 (which reach x 0.565) pass over it
    - {from: [0.573, -5.280], to: [0.573, -1.135], thickness: 0.110, z: [0.000, 0.720]}   # partition
objects:
  - {id: 1, name: phd_office_desk_shared, model: desk_shared, pose: [5.21, -4.57, 0.0, 0.0]}
  - {id: 2, name: phd_office_desk_shared_0, model: desk_shared, pose: [5.21, -3.16, 0.0, 0.0]}
  - {id: 3, name: phd_office_desk_shared_1, model: desk_shared, pose: [5.21, -1.74, 0.0, 0.0]}
  - {id: 4, name: phd_office_desk_shared_2, model: desk_shared, pose: [2.96, -4.55, 0.0, 0.0]}
  - {id: 5, name: phd_office_desk_shared_3, model: desk_shared, pose: [2.96, -3.13, 0.0, 0.0]}
  - {id: 6, name: phd_office_desk_shared_4, model: desk_shared, pose: [0.97, -4.56, 0.0, 0.0]}
  - {id: 7, name: phd_office_desk_shared_5, model: desk_shared, pose: [0.97, -3.14, 0.0, 0.0]}
  - {id: 8, name: phd_office_desk_shared_6, model: desk_shared, pose: [0.97, -1.74, 0.0, 0.0]}
  - {id: 9, name: phd_office_desk_shared_7, model: desk_shared, pose: [2.96, -1.74, 0.0, 0.0]}
  - {id: 10, name: phd_office_desk_shared_8, model: desk_shared, pose: [0.1, -3.16, 0.0, 0.0]}
  - {id: 11, name: phd_office_desk_shared_9, model: desk_shared, pose: [0.1, -4.57, 0.0, 0.0]}
  - {id: 12, name: phd_office_desk_shared_10, model: desk_shared, pose: [-1.28, -0.32, 0.0, 0.0]}
  - {id: 13, name: phd_office_boxes, model: boxes, pose: [5.19, 0.31, 0.0, 0.0]}
  - {id: 14, name: phd_office_drawer, model: drawer, pose: [2.07, 0.45, 0.0, 0.0]}
  - {id: 15, name: phd_office_shelf, model: shelf, pose: [-0.02, -1.78, 0.0, 1.59]}
  - {id: 16, name: phd_office_microwave, model: microwave, pose: [1.88, 0.42, 0.67, 3.14]}
  - {id: 17, name: phd_office_rack_coat, model: rack_coat, pose: [5.2, -0.49, 0.0, 0.0]}
  - {id: 18, name: phd_office_books, model: books, pose: [2.52, 0.45, 0.67, 0.1]}
