# Map server and map saver nodelets (monitor_map_ros): every key with its default. Loaded into the
# parent namespace, so each nodelet's private namespace gets its own section.
map_server:
  map_file: ""      # map_server YAML to load (required: set it in the launch file)
  frame_id: map     # frame of /map
map_saver:
  output_yaml: map.yaml   # YAML path; the image is written next to it
  mode: trinary           # trinary | scale | raw
  save_every_map: false   # false: save the first map received only
