# ontology/model_classes.yaml: the ontology class of a Gazebo model, by the model's name
# (the original S-AvE's models; the project's worlds/models/ give the same classes). A
# Gazebo world's object whose class comes from its model (docs/worlds.md) is looked up
# here; a model not listed keeps its own name as its class (books, drawer, shelf, ...).
# save-sim and the save commands read this file unless --class-map names another.
models:
  burner_stove: stove
  chair_fancy_1: dining_chair
  chair_foldable: chair
  chair_ikea_borje: chair
  chair_modern_1: chair
  bed_fullsize: bed
  desk_prof: corner_desk
  desk_shared: desk
  drawer_kitchen_1: kitchen_cabinet
  monitor_pc: monitor
  pc: computer
  rack_coat: coat_rack
  refrigerator_white_1: refrigerator
  sink_big_1: sink
  shower_small_1: shower
  sofa_large_1: sofa
  table_2person_1: table
  table_ikea_bjursta: table
  table_round_1: round_table
  table_tv: tv_table
  toilet_white_1: toilet
  tv_samsung: tv
