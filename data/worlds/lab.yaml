# The thesis' robotics-lab environment (thesis 7.2.1, figure 7.12, figure 7.28): lab1 is the
# robotics lab, mainly an office area, with free space at the bottom left and a sofa and a
# kitchen area at the bottom right; lab2 and lab4 are offices, lab3 a corridor, lab5 a
# workshop/storage room. The corridor connects the other four rooms (four edges).
# Coordinates in metres, angles in degrees; schema: docs/world_format.md.
name: lab
description: robotics lab (office area, sofa, kitchen corner), two offices, corridor, workshop
wall_height: 2.5
wall_thickness: 0.12
lintel_height: 2.0

rooms:
  - name: lab1
    room_type: office
    polygon: [[0, 0], [10, 0], [10, 7], [0, 7]]
    areas:
      - {room_type: kitchenette, polygon: [[7.2, 0], [10, 0], [10, 3.2], [7.2, 3.2]]}
      - {room_type: living_room, polygon: [[5.2, 0], [7.2, 0], [7.2, 3.2], [5.2, 3.2]]}
  - name: lab2
    room_type: office
    polygon: [[0, 9], [4, 9], [4, 13], [0, 13]]
  - name: lab3
    room_type: corridor
    polygon: [[0, 7], [14, 7], [14, 9], [0, 9]]
  - name: lab4
    room_type: office
    polygon: [[4, 9], [8, 9], [8, 13], [4, 13]]
  - name: lab5
    room_type: engine_room
    polygon: [[10, 2], [14, 2], [14, 7], [10, 7]]

doorways:
  - {name: door_lab1_lab3, rooms: [lab1, lab3], center: [7.9, 7.0], width: 0.9}
  - {name: door_lab2_lab3, rooms: [lab2, lab3], center: [2.0, 9.0], width: 0.8}
  - {name: door_lab4_lab3, rooms: [lab4, lab3], center: [6.0, 9.0], width: 0.8}
  - {name: door_lab5_lab3, rooms: [lab5, lab3], center: [12.3, 7.0], width: 0.9}

furniture:
  # --- lab1 office area: a row of desks along the top wall and a second row
  - {name: desk_a1, kind: table, center: [1.0, 6.5], size: [1.6, 0.8, 0.75]}
  - {name: desk_a2, kind: table, center: [2.75, 6.5], size: [1.6, 0.8, 0.75]}
  - {name: desk_a3, kind: table, center: [4.5, 6.5], size: [1.6, 0.8, 0.75]}
  - {name: chair_a1, kind: chair, class: chair, center: [1.0, 5.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_a2, kind: chair, class: chair, center: [2.75, 5.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_a3, kind: chair, class: chair, center: [4.5, 5.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: desk_b1, kind: table, center: [1.0, 4.3], size: [1.6, 0.8, 0.75]}
  - {name: desk_b2, kind: table, center: [2.75, 4.3], size: [1.6, 0.8, 0.75]}
  - {name: desk_b3, kind: table, center: [4.5, 4.3], size: [1.6, 0.8, 0.75]}
  - {name: chair_b1, kind: chair, class: chair, center: [1.0, 3.55], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_b2, kind: chair, class: chair, center: [2.75, 3.55], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_b3, kind: chair, class: chair, center: [4.5, 3.55], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: desk_c1, kind: table, center: [9.54, 4.6], size: [1.6, 0.8, 0.75], yaw: 90}
  - {name: desk_c2, kind: table, center: [9.54, 6.25], size: [1.4, 0.8, 0.75], yaw: 90}
  - {name: chair_c1, kind: chair, class: chair, center: [8.8, 4.6], size: [0.5, 0.5, 0.95], color: [40, 40, 45]}
  - {name: chair_c2, kind: chair, class: chair, center: [8.8, 6.25], size: [0.5, 0.5, 0.95], color: [40, 40, 45]}
  - {name: robot_bench, kind: table, center: [6.9, 5.2], size: [1.8, 0.9, 0.9], color: [170, 170, 175]}
  - {name: cabinet_lab1, kind: box, center: [0.3, 1.2], size: [0.45, 1.8, 1.9], color: [200, 200, 205]}
  # --- lab1 bottom right: sofa corner and kitchen corner
  - {name: sofa_lab1, kind: box, class: couch, center: [5.75, 1.4], size: [0.9, 2.0, 0.85], color: [150, 60, 55]}
  - {name: coffee_table_lab1, kind: table, center: [6.75, 1.4], size: [0.55, 1.0, 0.45]}
  - {name: fridge_lab1, kind: box, class: refrigerator, center: [9.6, 0.42], size: [0.65, 0.65, 1.6], color: [225, 228, 232]}
  - {name: kitchen_counter_lab1, kind: box, center: [8.35, 0.36], size: [1.9, 0.6, 0.9], color: [205, 200, 190]}
  - {name: kitchen_table_lab1, kind: table, class: dining table, center: [8.6, 2.2], size: [0.9, 0.8, 0.75]}
  - {name: kitchen_chair_1, kind: chair, class: chair, center: [8.6, 1.5], size: [0.45, 0.45, 0.9], yaw: 90}
  - {name: kitchen_chair_2, kind: chair, class: chair, center: [8.6, 2.9], size: [0.45, 0.45, 0.9], yaw: -90}
  # --- lab2 office
  - {name: desk_lab2_1, kind: table, center: [0.5, 11.0], size: [1.6, 0.8, 0.75], yaw: 90}
  - {name: desk_lab2_2, kind: table, center: [3.1, 12.5], size: [1.6, 0.8, 0.75]}
  - {name: chair_lab2_1, kind: chair, class: chair, center: [1.25, 11.0], size: [0.5, 0.5, 0.95], yaw: 180, color: [40, 40, 45]}
  - {name: chair_lab2_2, kind: chair, class: chair, center: [3.1, 11.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: shelf_lab2, kind: shelf, center: [3.76, 10.3], size: [0.35, 1.2, 1.9], yaw: 180}
  # --- lab4 office
  - {name: desk_lab4_1, kind: table, center: [7.5, 11.2], size: [1.6, 0.8, 0.75], yaw: 90}
  - {name: desk_lab4_2, kind: table, center: [5.0, 12.5], size: [1.6, 0.8, 0.75]}
  - {name: chair_lab4_1, kind: chair, class: chair, center: [6.75, 11.2], size: [0.5, 0.5, 0.95], color: [40, 40, 45]}
  - {name: chair_lab4_2, kind: chair, class: chair, center: [5.0, 11.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: shelf_lab4, kind: shelf, center: [4.24, 10.4], size: [0.35, 1.2, 1.9]}
  # the sofa keeps the doorway's passage free (it stood 0.2 m into it, x 6.2-7.8: the
  # passage was 0.6 m wide beside it and the laser check of the doorway saw the sofa)
  - {name: sofa_lab4, kind: box, class: couch, center: [7.22, 9.55], size: [1.4, 0.8, 0.8], color: [80, 110, 80]}
  # --- lab3 corridor
  - {name: corridor_cabinet, kind: box, center: [4.5, 8.75], size: [1.8, 0.4, 1.2], color: [200, 200, 205]}
  - {name: corridor_bench, kind: box, class: bench, center: [10.5, 8.75], size: [1.4, 0.4, 0.45], color: [140, 100, 60]}
  # --- lab5 workshop / storage
  - {name: workbench, kind: table, center: [12.0, 4.2], size: [2.0, 0.9, 0.9], color: [120, 120, 125]}
  - {name: storage_shelf_1, kind: shelf, center: [13.76, 3.5], size: [0.45, 2.0, 2.0], yaw: 180, color: [150, 150, 160]}
  - {name: storage_shelf_2, kind: shelf, center: [13.76, 5.8], size: [0.45, 2.0, 2.0], yaw: 180, color: [150, 150, 160]}
  - {name: storage_shelf_3, kind: shelf, center: [11.2, 2.3], size: [0.45, 2.0, 2.0], yaw: 90, color: [150, 150, 160]}
  - {name: parts_boxes, kind: box, center: [10.4, 5.8], size: [0.6, 1.2, 0.6], color: [190, 150, 90]}
  - {name: workshop_stool, kind: chair, class: chair, center: [12.0, 3.4], size: [0.4, 0.4, 0.7], yaw: 90}

objects:
  # lab1 desks
  - {name: monitor_a1, class: tv, on_top_of: desk_a1, position: [1.0, 6.75], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_a1, class: keyboard, on_top_of: desk_a1, position: [1.0, 6.35]}
  - {name: mouse_a1, class: mouse, on_top_of: desk_a1, position: [1.4, 6.35]}
  - {name: cup_a1, class: cup, on_top_of: desk_a1, position: [0.4, 6.3]}
  - {name: laptop_a2, class: laptop, on_top_of: desk_a2, position: [2.6, 6.5]}
  - {name: mouse_a2, class: mouse, on_top_of: desk_a2, position: [3.0, 6.4]}
  - {name: book_a2, class: book, on_top_of: desk_a2, position: [3.3, 6.7]}
  - {name: monitor_a3, class: tv, on_top_of: desk_a3, position: [4.5, 6.75], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_a3, class: keyboard, on_top_of: desk_a3, position: [4.5, 6.35]}
  - {name: bottle_a3, class: bottle, on_top_of: desk_a3, position: [5.1, 6.6]}
  - {name: laptop_b1, class: laptop, on_top_of: desk_b1, position: [1.1, 4.35]}
  - {name: cell_phone_b1, class: cell phone, on_top_of: desk_b1, position: [0.5, 4.2]}
  - {name: monitor_b2, class: tv, on_top_of: desk_b2, position: [2.75, 4.55], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_b2, class: keyboard, on_top_of: desk_b2, position: [2.75, 4.15]}
  - {name: mouse_b2, class: mouse, on_top_of: desk_b2, position: [3.15, 4.15]}
  - {name: book_b3, class: book, on_top_of: desk_b3, position: [4.2, 4.3]}
  - {name: cup_b3, class: cup, on_top_of: desk_b3, position: [4.9, 4.2]}
  - {name: laptop_c1, class: laptop, on_top_of: desk_c1, position: [9.55, 4.6], yaw: 90}
  - {name: monitor_c2, class: tv, on_top_of: desk_c2, position: [9.8, 6.25], size: [0.55, 0.06, 0.38], yaw: 90}
  - {name: keyboard_c2, class: keyboard, on_top_of: desk_c2, position: [9.45, 6.25], yaw: 90}
  - {name: scissors_bench, class: scissors, on_top_of: robot_bench, position: [6.5, 5.0]}
  - {name: laptop_bench, class: laptop, on_top_of: robot_bench, position: [7.3, 5.3]}
  - {name: backpack_lab1, class: backpack, position: [0.6, 2.6, 0.0]}
  - {name: potted_plant_lab1, class: potted plant, position: [5.7, 6.7, 0.0], size: [0.4, 0.4, 1.0]}
  - {name: clock_lab1, class: clock, position: [3.0, 0.1, 1.8]}
  # lab1 sofa and kitchen corner (a bowl is searched here in figure 7.28)
  - {name: remote_lab1, class: remote, on_top_of: coffee_table_lab1, position: [6.7, 1.2], yaw: 80}
  - {name: book_lab1, class: book, on_top_of: coffee_table_lab1, position: [6.8, 1.6]}
  - {name: sink_lab1, class: sink, on_top_of: kitchen_counter_lab1, position: [8.0, 0.36], size: [0.45, 0.45, 0.05]}
  - {name: microwave_lab1, class: microwave, on_top_of: kitchen_counter_lab1, position: [9.0, 0.33]}
  - {name: bowl_lab1, class: bowl, on_top_of: kitchen_counter_lab1, position: [7.6, 0.4]}
  - {name: cup_lab1_1, class: cup, on_top_of: kitchen_counter_lab1, position: [8.4, 0.5]}
  - {name: cup_lab1_2, class: cup, on_top_of: kitchen_table_lab1, position: [8.4, 2.1]}
  - {name: bottle_lab1, class: bottle, on_top_of: kitchen_table_lab1, position: [8.8, 2.3]}
  - {name: spoon_lab1, class: spoon, on_top_of: kitchen_table_lab1, position: [8.5, 2.35]}
  # lab2
  - {name: laptop_lab2, class: laptop, on_top_of: desk_lab2_1, position: [0.5, 11.2], yaw: 90}
  - {name: mouse_lab2, class: mouse, on_top_of: desk_lab2_1, position: [0.55, 10.6]}
  - {name: monitor_lab2, class: tv, on_top_of: desk_lab2_2, position: [3.1, 12.75], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_lab2, class: keyboard, on_top_of: desk_lab2_2, position: [3.1, 12.35]}
  - {name: book_lab2_1, class: book, position: [3.8, 10.0, 0.42], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: book_lab2_2, class: book, position: [3.8, 10.5, 1.0], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: potted_plant_lab2, class: potted plant, position: [0.4, 9.4, 0.0], size: [0.35, 0.35, 0.8]}
  # lab4
  - {name: laptop_lab4, class: laptop, on_top_of: desk_lab4_1, position: [7.5, 11.0], yaw: -90}
  - {name: cup_lab4, class: cup, on_top_of: desk_lab4_1, position: [7.55, 11.7]}
  - {name: monitor_lab4, class: tv, on_top_of: desk_lab4_2, position: [5.0, 12.75], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_lab4, class: keyboard, on_top_of: desk_lab4_2, position: [5.0, 12.35]}
  - {name: mouse_lab4, class: mouse, on_top_of: desk_lab4_2, position: [5.4, 12.35]}
  - {name: book_lab4, class: book, position: [4.2, 10.4, 0.42], size: [0.22, 0.04, 0.28], yaw: 90}
  # lab3 corridor
  - {name: potted_plant_lab3, class: potted plant, position: [13.6, 8.6, 0.0], size: [0.4, 0.4, 1.0]}
  - {name: bottle_lab3, class: bottle, on_top_of: corridor_cabinet, position: [4.0, 8.75]}
  # lab5 workshop
  - {name: scissors_lab5, class: scissors, on_top_of: workbench, position: [11.6, 4.3]}
  - {name: bottle_lab5_1, class: bottle, on_top_of: workbench, position: [12.6, 4.4]}
  - {name: laptop_lab5, class: laptop, on_top_of: workbench, position: [12.2, 4.1]}
  - {name: suitcase_lab5, class: suitcase, position: [10.5, 6.6, 0.0]}
  - {name: sports_ball_lab5, class: sports ball, position: [13.75, 5.8, 0.42]}
  - {name: backpack_lab5, class: backpack, position: [13.75, 3.2, 1.18], size: [0.3, 0.2, 0.4]}

start_poses:
  "1": [2.5, 1.8, 0]        # lab1, free space at the bottom left
  "2": [6.0, 8.0, 0]        # corridor
  "3": [2.0, 10.5, -90]     # lab2

settings:
  # figure 7.28: a bowl hidden in the kitchen area of lab1
  bowl_lab1: {object: bowl, start: "1", target: bowl_lab1, likely: [kitchen, kitchenette, dining_room]}
  mouse_lab2: {object: mouse, start: "2", target: mouse_lab2, likely: [office, home_office]}
  scissors_lab5: {object: scissors, start: "1", target: scissors_lab5}
