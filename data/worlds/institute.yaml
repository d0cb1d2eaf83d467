# Part of a university floor, the thesis' institute environment (thesis 7.2.1, figure 7.13):
# institute1 is a corridor with a copier in the open area on the left, institute2 a
# kitchen with a dining table, institute3 a meeting room, institute4 a bathroom with a
# toilet and institute5 a secretariat. The corridor connects the other four rooms.
# Coordinates in metres, angles in degrees; schema: docs/world_format.md.
name: institute
description: corridor with copier area, kitchen with dining table, meeting room, bathroom, secretariat
wall_height: 2.5
wall_thickness: 0.12
lintel_height: 2.0

rooms:
  - name: institute1
    room_type: corridor
    polygon: [[0, 0], [21.5, 0], [21.5, 2.2], [4, 2.2], [4, 6], [0, 6]]
    areas:
      - {room_type: office, polygon: [[0, 2.2], [4, 2.2], [4, 6], [0, 6]]}
  - name: institute2
    room_type: kitchen
    polygon: [[4, 2.2], [9, 2.2], [9, 7], [4, 7]]
    areas:
      - {room_type: kitchen, polygon: [[4, 5.2], [9, 5.2], [9, 7], [4, 7]]}
      - {room_type: dining_room, polygon: [[4, 2.2], [9, 2.2], [9, 5.2], [4, 5.2]]}
  - name: institute3
    room_type: conference_room
    polygon: [[9, 2.2], [15, 2.2], [15, 7], [9, 7]]
  - name: institute4
    room_type: shower
    polygon: [[15, 2.2], [17.5, 2.2], [17.5, 5.2], [15, 5.2]]
  - name: institute5
    room_type: office
    polygon: [[17.5, 2.2], [21.5, 2.2], [21.5, 7], [17.5, 7]]
    areas:
      - {room_type: reception, polygon: [[17.5, 2.2], [21.5, 2.2], [21.5, 3.6], [17.5, 3.6]]}

doorways:
  - {name: door_institute1_institute2, rooms: [institute1, institute2], center: [6.6, 2.2], width: 0.9}
  - {name: door_institute1_institute3, rooms: [institute1, institute3], center: [10.0, 2.2], width: 0.9}
  - {name: door_institute1_institute4, rooms: [institute1, institute4], center: [16.0, 2.2], width: 0.8}
  - {name: door_institute1_institute5, rooms: [institute1, institute5], center: [18.4, 2.2], width: 0.9}

furniture:
  # --- institute1: open area with the copier, corridor furniture
  - {name: copier, kind: box, center: [0.45, 4.6], size: [0.7, 0.8, 1.15], color: [215, 215, 210]}
  - {name: paper_shelf, kind: shelf, center: [0.26, 3.2], size: [0.4, 1.2, 1.4], color: [160, 160, 165]}
  - {name: notice_table, kind: table, center: [2.6, 5.5], size: [1.2, 0.6, 0.75]}
  - {name: waiting_bench, kind: box, class: bench, center: [8.0, 0.3], size: [1.6, 0.4, 0.45], color: [140, 100, 60]}
  - {name: corridor_cabinet_1, kind: box, center: [13.0, 0.26], size: [1.8, 0.4, 1.1], color: [200, 200, 205]}
  - {name: corridor_cabinet_2, kind: box, center: [20.0, 0.26], size: [1.2, 0.4, 1.9], color: [200, 200, 205]}
  # --- institute2: kitchen counter along the top wall, dining table
  - {name: counter_institute2, kind: box, center: [6.2, 6.64], size: [3.4, 0.6, 0.9], color: [205, 200, 190]}
  - {name: fridge_institute2, kind: box, class: refrigerator, center: [8.55, 6.6], size: [0.7, 0.65, 1.85], color: [225, 228, 232]}
  - {name: oven_institute2, kind: box, class: oven, center: [4.4, 6.64], size: [0.6, 0.6, 0.9], color: [60, 60, 64]}
  - {name: kitchen_cabinet_institute2, kind: box, center: [6.2, 6.76], size: [3.4, 0.35, 0.7], z: 1.5, color: [235, 232, 225]}
  - {name: dining_table_institute2, kind: table, class: dining table, center: [6.5, 4.1], size: [1.8, 0.9, 0.75]}
  - {name: chair_i2_1, kind: chair, class: chair, center: [6.0, 3.35], size: [0.45, 0.45, 0.9], yaw: 90}
  - {name: chair_i2_2, kind: chair, class: chair, center: [7.0, 3.35], size: [0.45, 0.45, 0.9], yaw: 90}
  - {name: chair_i2_3, kind: chair, class: chair, center: [6.0, 4.85], size: [0.45, 0.45, 0.9], yaw: -90}
  - {name: chair_i2_4, kind: chair, class: chair, center: [7.0, 4.85], size: [0.45, 0.45, 0.9], yaw: -90}
  - {name: chair_i2_5, kind: chair, class: chair, center: [5.25, 4.1], size: [0.45, 0.45, 0.9]}
  # --- institute3: meeting room
  - {name: meeting_table, kind: table, class: dining table, center: [12.3, 4.7], size: [3.2, 1.2, 0.75], color: [200, 190, 170]}
  - {name: chair_i3_1, kind: chair, class: chair, center: [11.2, 3.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_i3_2, kind: chair, class: chair, center: [12.3, 3.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_i3_3, kind: chair, class: chair, center: [13.4, 3.75], size: [0.5, 0.5, 0.95], yaw: 90, color: [40, 40, 45]}
  - {name: chair_i3_4, kind: chair, class: chair, center: [11.2, 5.65], size: [0.5, 0.5, 0.95], yaw: -90, color: [40, 40, 45]}
  - {name: chair_i3_5, kind: chair, class: chair, center: [12.3, 5.65], size: [0.5, 0.5, 0.95], yaw: -90, color: [40, 40, 45]}
  - {name: chair_i3_6, kind: chair, class: chair, center: [13.4, 5.65], size: [0.5, 0.5, 0.95], yaw: -90, color: [40, 40, 45]}
  - {name: chair_i3_7, kind: chair, class: chair, center: [14.35, 4.7], size: [0.5, 0.5, 0.95], yaw: 180, color: [40, 40, 45]}
  - {name: tv_institute3, kind: box, class: tv, center: [9.1, 4.7], size: [0.08, 1.3, 0.75], z: 1.0, color: [25, 25, 30]}
  - {name: sideboard_institute3, kind: box, center: [12.3, 6.72], size: [2.0, 0.45, 0.8], color: [150, 110, 75]}
  # --- institute4: bathroom
  - {name: toilet_institute4, kind: box, class: toilet, center: [17.05, 4.5], size: [0.65, 0.4, 0.75], yaw: 180, color: [245, 245, 245]}
  - {name: toilet_partition, kind: box, center: [16.5, 4.3], size: [0.05, 1.8, 2.0], color: [180, 190, 200]}
  - {name: vanity_institute4, kind: box, center: [15.3, 4.2], size: [0.5, 1.2, 0.85], color: [200, 200, 205]}
  # --- institute5: secretariat
  - {name: reception_desk, kind: box, center: [19.6, 3.6], size: [2.2, 0.6, 1.05], color: [150, 110, 75]}
  - {name: desk_i5_1, kind: table, center: [19.6, 4.5], size: [1.6, 0.8, 0.75]}
  - {name: chair_i5_1, kind: chair, class: chair, center: [19.6, 5.25], size: [0.5, 0.5, 0.95], yaw: -90, color: [40, 40, 45]}
  - {name: desk_i5_2, kind: table, center: [21.04, 5.8], size: [1.6, 0.8, 0.75], yaw: 90}
  - {name: chair_i5_2, kind: chair, class: chair, center: [20.3, 5.8], size: [0.5, 0.5, 0.95], color: [40, 40, 45]}
  - {name: shelf_i5_1, kind: shelf, center: [17.76, 5.6], size: [0.4, 2.0, 2.0], color: [170, 130, 90]}
  - {name: cabinet_i5, kind: box, center: [19.0, 6.74], size: [1.6, 0.4, 1.2], color: [200, 200, 205]}

objects:
  # institute1
  - {name: potted_plant_i1_1, class: potted plant, position: [3.6, 2.6, 0.0], size: [0.4, 0.4, 1.0]}
  - {name: potted_plant_i1_2, class: potted plant, position: [21.2, 1.8, 0.0], size: [0.4, 0.4, 1.0]}
  - {name: book_i1, class: book, on_top_of: notice_table, position: [2.4, 5.5]}
  - {name: cup_i1, class: cup, on_top_of: notice_table, position: [2.9, 5.4]}
  - {name: clock_i1, class: clock, position: [11.0, 0.1, 1.9]}
  - {name: backpack_i1, class: backpack, position: [8.5, 0.3, 0.45]}
  # institute2 kitchen
  - {name: sink_i2, class: sink, on_top_of: counter_institute2, position: [5.6, 6.6], size: [0.5, 0.45, 0.05]}
  - {name: microwave_i2, class: microwave, on_top_of: counter_institute2, position: [7.4, 6.65]}
  - {name: toaster_i2, class: toaster, on_top_of: counter_institute2, position: [6.6, 6.7]}
  - {name: bottle_i2_1, class: bottle, on_top_of: counter_institute2, position: [5.0, 6.7]}
  - {name: cup_i2_1, class: cup, on_top_of: counter_institute2, position: [6.2, 6.55]}
  - {name: bowl_i2_1, class: bowl, on_top_of: counter_institute2, position: [7.9, 6.55]}
  - {name: knife_i2, class: knife, on_top_of: counter_institute2, position: [6.0, 6.45]}
  - {name: spoon_i2, class: spoon, on_top_of: dining_table_institute2, position: [6.3, 4.2]}
  - {name: fork_i2, class: fork, on_top_of: dining_table_institute2, position: [6.9, 4.0], yaw: 90}
  - {name: cup_i2_2, class: cup, on_top_of: dining_table_institute2, position: [6.6, 3.9]}
  - {name: bowl_i2_2, class: bowl, on_top_of: dining_table_institute2, position: [7.1, 4.3]}
  - {name: banana_i2, class: banana, on_top_of: dining_table_institute2, position: [5.9, 4.0]}
  - {name: apple_i2, class: apple, on_top_of: dining_table_institute2, position: [5.85, 4.25]}
  # institute3 meeting room
  - {name: laptop_i3, class: laptop, on_top_of: meeting_table, position: [11.5, 4.4]}
  - {name: cup_i3_1, class: cup, on_top_of: meeting_table, position: [12.5, 4.3]}
  - {name: bottle_i3_1, class: bottle, on_top_of: meeting_table, position: [12.8, 5.0]}
  - {name: bottle_i3_2, class: bottle, on_top_of: meeting_table, position: [13.3, 4.9]}
  - {name: remote_i3, class: remote, on_top_of: meeting_table, position: [13.6, 4.5], yaw: 30}
  - {name: potted_plant_i3, class: potted plant, position: [14.6, 6.6, 0.0], size: [0.4, 0.4, 1.1]}
  - {name: book_i3, class: book, on_top_of: sideboard_institute3, position: [12.0, 6.72]}
  # institute4 bathroom
  - {name: sink_i4, class: sink, on_top_of: vanity_institute4, position: [15.3, 4.2], size: [0.45, 0.5, 0.06]}
  - {name: toothbrush_i4, class: toothbrush, on_top_of: vanity_institute4, position: [15.2, 3.8]}
  - {name: hair_drier_i4, class: hair drier, on_top_of: vanity_institute4, position: [15.35, 4.6]}
  - {name: bottle_i4, class: bottle, on_top_of: vanity_institute4, position: [15.4, 3.75], size: [0.06, 0.06, 0.2]}
  # institute5 secretariat
  - {name: monitor_i5_1, class: tv, on_top_of: desk_i5_1, position: [19.6, 4.25], size: [0.55, 0.06, 0.38]}
  - {name: keyboard_i5_1, class: keyboard, on_top_of: desk_i5_1, position: [19.6, 4.6]}
  - {name: mouse_i5_1, class: mouse, on_top_of: desk_i5_1, position: [20.05, 4.65]}
  - {name: laptop_i5_2, class: laptop, on_top_of: desk_i5_2, position: [21.1, 5.8], yaw: -90}
  - {name: cell_phone_i5, class: cell phone, on_top_of: desk_i5_2, position: [21.0, 6.3]}
  - {name: book_i5_1, class: book, position: [17.76, 5.2, 0.42], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: book_i5_2, class: book, position: [17.76, 6.0, 1.0], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: scissors_i5, class: scissors, on_top_of: reception_desk, position: [19.0, 3.6]}
  - {name: clock_i5, class: clock, position: [21.4, 4.5, 1.8], size: [0.05, 0.3, 0.3]}
  - {name: potted_plant_i5, class: potted plant, on_top_of: cabinet_i5, position: [18.5, 6.74], size: [0.25, 0.25, 0.4]}

start_poses:
  "1": [2.0, 1.1, 0]        # open area of the corridor
  "2": [12.0, 1.1, 180]     # middle of the corridor
  "3": [6.5, 5.7, -90]      # kitchen

settings:
  spoon_kitchen: {object: spoon, start: "1", target: spoon_i2, likely: [kitchen, kitchenette, dining_room]}
  toothbrush_bathroom: {object: toothbrush, start: "2", target: toothbrush_i4}
  mouse_secretariat: {object: mouse, start: "3", target: mouse_i5_1, likely: [office, home_office]}
