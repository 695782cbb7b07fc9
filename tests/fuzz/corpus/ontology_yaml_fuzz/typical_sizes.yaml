# Typical object sizes by class: the ontology S-AvE corrects partly seen objects with.
#
# Built from the original S-AvE ontology (44 environment-prefixed entries such as
# prof_office_desk_shared; see docs/algorithms.md). One entry per plain class: the entries
# of every environment that map to the class were merged, with the planar sizes sorted
# (x the larger) and averaged, and the heights averaged; `source` lists them. Only
# max(x, y) / 2 and z enter the S-AvE formulas.
#
# A class missing here (couch: the original had no ta2_couch entry) falls back to AVE
# behaviour, and the NextBestView response says so.
#
# Units: metres.
classes:
  shelf:           {x: 1.0,   y: 0.5,   z: 2.0,  source: [prof_office_shelf, phd_office_shelf, rococolab_shelf]}
  desk:            {x: 1.5,   y: 0.8,   z: 1.1,  source: [prof_office_desk_shared, phd_office_desk_shared, rococolab_desk_shared]}
  corner_desk:     {x: 1.5,   y: 1.5,   z: 1.1,  source: [prof_office_desk_prof]}
  office_chair:    {x: 0.5,   y: 0.5,   z: 1.3,  source: [prof_office_office_chair]}
  monitor:         {x: 0.6,   y: 0.2,   z: 0.5,  source: [prof_office_monitor_pc]}
  books:           {x: 0.167, y: 0.167, z: 0.5,  source: [prof_office_books (0.2), phd_office_books (0.15), rococolab_books (0.15)]}
  drawer:          {x: 1.0,   y: 0.5,   z: 1.0,  source: [phd_office_drawer, rococolab_drawer, apartment_4_drawer]}
  boxes:           {x: 0.6,   y: 0.6,   z: 0.8,  source: [phd_office_boxes]}
  microwave:       {x: 0.6,   y: 0.35,  z: 0.35, source: [phd_office_microwave (0.6 x 0.2 x 0.3), apartment_4_microwave (0.6 x 0.5 x 0.4)]}
  coat_rack:       {x: 0.15,  y: 0.15,  z: 1.55, source: [phd_office_rack_coat (1.5), apartment_4_rack_coat (1.6)]}
  computer:        {x: 0.5,   y: 0.25,  z: 0.5,  source: [rococolab_pc]}
  table:           {x: 1.5,   y: 1.0,   z: 1.3,  source: [apartment_4_table_2person_1, ta2_table_ikea_bjursta]}
  round_table:     {x: 1.5,   y: 1.5,   z: 1.2,  source: [apartment_4_table_round_1]}
  refrigerator:    {x: 1.0,   y: 1.0,   z: 1.8,  source: [apartment_4_refrigerator_white_1]}
  dining_chair:    {x: 0.6,   y: 0.6,   z: 1.3,  source: [apartment_4_chair_fancy_1]}
  chair:           {x: 0.5,   y: 0.5,   z: 1.0,  source: [apartment_4_chair_foldable, ta2_chair_ikea_borje]}
  kitchen_cabinet: {x: 0.8,   y: 0.8,   z: 1.1,  source: [apartment_4_drawer_kitchen_1]}
  stove:           {x: 0.8,   y: 0.8,   z: 1.0,  source: [apartment_4_burner_stove, ta2_burner_stove]}
  sink:            {x: 0.8,   y: 0.8,   z: 1.1,  source: [apartment_4_sink, ta2_sink]}
  trashcan:        {x: 0.4,   y: 0.3,   z: 0.4,  source: [apartment_4_trashcan]}
  sofa:            {x: 2.2,   y: 0.8,   z: 0.8,  source: [apartment_4_sofa_large_1]}
  tv:              {x: 0.85,  y: 0.2,   z: 0.65, source: [apartment_4_tv_samsung (0.8 x 0.3 x 0.7), ta2_tv_samsung (0.9 x 0.1 x 0.6)]}
  tv_table:        {x: 1.25,  y: 0.65,  z: 0.55, source: [apartment_4_table_tv (1.0 x 0.5 x 0.5), ta2_table_tv (1.5 x 0.8 x 0.6)]}
  cabinet:         {x: 1.0,   y: 0.5,   z: 1.0,  source: [ta2_cabinet_ikea_malm_big]}
  tomato_sauce:    {x: 0.4,   y: 0.4,   z: 0.8,  source: [ta2_tomato_sauce]}
  milk:            {x: 0.10,  y: 0.05,  z: 0.10, source: [ta2_milk]}
  zwieback:        {x: 0.10,  y: 0.10,  z: 0.10, source: [ta2_zwieback]}
  salt:            {x: 0.02,  y: 0.02,  z: 0.04, source: [ta2_salt]}
