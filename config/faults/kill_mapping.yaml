# The mapping node SIGKILLed at 120 s (executed by the benchmark driver; roslaunch
# respawns it and it reloads its last saved map).
name: kill_mapping
description: mapping_node killed at 120 s
faults:
  - kind: kill_node
    start: 120.0
    node: /mapping_node
