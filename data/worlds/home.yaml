# The thesis' home environment (thesis 7.2.1, figures 7.11 and 7.22, table 7.3): a small
# flat of three rooms. home1 (bottom) is an open kitchen, dining and living room, home2
# (top right) a bedroom with an office corner, home3 (top left) the anteroom; home1
# connects to both. Coordinates in metres, angles in degrees; schema: docs/world_format.md.
name: home
description: small flat - home1 kitchen/dining/living, home2 bedroom with office corner, home3 anteroom
wall_height: 2.5
wall_thickness: 0.12
lintel_height: 2.0

rooms:
  - name: home1
    room_type: living_room
    polygon: [[0, 0], [7, 0], [7, 5], [0, 5]]
    areas:
      - {room_type: kitchen, polygon: [[0, 0], [2.2, 0], [2.2, 3.6], [0, 3.6]]}
      - {room_type: dining_room, polygon: [[2.2, 0], [4.4, 0], [4.4, 3.6], [2.2, 3.6]]}
      - {room_type: living_room, polygon: [[4.4, 0], [7, 0], [7, 5], [4.4, 5]]}
  - name: home2
    room_type: bedroom
    polygon: [[2.7, 5], [7, 5], [7, 9], [2.7, 9]]
    areas:
      - {room_type: home_office, polygon: [[5.5, 6.9], [7, 6.9], [7, 9], [5.5, 9]]}
  - name: home3
    room_type: corridor
    polygon: [[0, 5], [2.7, 5], [2.7, 7.8], [0, 7.8]]

doorways:
  - {name: door_home1_home3, rooms: [home1, home3], center: [1.35, 5.0], width: 0.8}
  - {name: door_home1_home2, rooms: [home1, home2], center: [3.4, 5.0], width: 0.8}

furniture:
  # --- home1: kitchen along the left wall
  - {name: fridge, kind: box, class: refrigerator, center: [0.39, 0.39], size: [0.65, 0.65, 1.8], color: [225, 228, 232]}
  - {name: counter_sink, kind: box, center: [0.36, 1.35], size: [0.6, 1.2, 0.9], color: [205, 200, 190]}
  - {name: oven, kind: box, class: oven, center: [0.36, 2.25], size: [0.6, 0.6, 0.9], color: [60, 60, 64]}
  - {name: counter_stove, kind: box, center: [0.36, 2.88], size: [0.6, 0.66, 0.9], color: [205, 200, 190]}
  - {name: wall_cabinet, kind: box, center: [0.24, 1.9], size: [0.35, 2.3, 0.7], z: 1.5, color: [235, 232, 225]}
  # --- home1: dining table with four chairs
  - {name: dining_table, kind: table, class: dining table, center: [3.3, 1.6], size: [1.4, 0.9, 0.75]}
  - {name: dining_chair_1, kind: chair, class: chair, center: [2.95, 0.84], size: [0.45, 0.45, 0.9], yaw: 90}
  - {name: dining_chair_2, kind: chair, class: chair, center: [3.65, 0.84], size: [0.45, 0.45, 0.9], yaw: 90}
  - {name: dining_chair_3, kind: chair, class: chair, center: [2.95, 2.36], size: [0.45, 0.45, 0.9], yaw: -90}
  - {name: dining_chair_4, kind: chair, class: chair, center: [3.65, 2.36], size: [0.45, 0.45, 0.9], yaw: -90}
  # --- home1: living area, sofa facing the TV on the top wall
  - {name: sofa, kind: box, class: couch, center: [5.8, 0.52], size: [2.0, 0.9, 0.85], color: [70, 95, 150]}
  - {name: armchair, kind: box, class: chair, center: [4.75, 1.8], size: [0.8, 0.8, 0.85], color: [90, 115, 160]}
  - {name: coffee_table, kind: table, center: [5.8, 1.75], size: [1.1, 0.6, 0.45]}
  - {name: tv_stand, kind: box, center: [5.8, 4.71], size: [1.6, 0.45, 0.5], color: [90, 70, 55]}
  - {name: tv, kind: box, class: tv, center: [5.8, 4.75], size: [1.1, 0.08, 0.65], z: 0.5, color: [25, 25, 30]}
  - {name: bookshelf, kind: shelf, center: [6.76, 3.0], size: [0.35, 1.0, 1.8], yaw: 180}
  # --- home2: bedroom
  - {name: bed, kind: box, class: bed, center: [4.7, 7.97], size: [1.6, 1.94, 0.55], color: [235, 225, 200]}
  - {name: nightstand, kind: box, center: [3.6, 8.7], size: [0.45, 0.4, 0.5], color: [150, 110, 75]}
  - {name: wardrobe, kind: box, center: [3.06, 7.0], size: [0.6, 2.0, 2.0], color: [180, 150, 115]}
  - {name: dresser, kind: box, center: [5.9, 5.31], size: [1.4, 0.5, 0.85], color: [160, 120, 85]}
  # --- home2: office corner, top right
  - {name: desk, kind: table, center: [6.64, 8.1], size: [0.6, 1.4, 0.75]}
  - {name: office_chair, kind: chair, class: chair, center: [6.05, 8.1], size: [0.5, 0.5, 0.95], color: [40, 40, 45]}
  # --- home3: anteroom
  - {name: shoe_cabinet, kind: box, center: [0.26, 6.1], size: [0.4, 1.2, 1.0], color: [200, 190, 170]}
  - {name: bench, kind: box, class: bench, center: [0.26, 7.3], size: [0.4, 0.7, 0.45], color: [140, 100, 60]}
  - {name: coat_wardrobe, kind: box, center: [2.39, 6.9], size: [0.5, 1.4, 2.0], color: [180, 150, 115]}
  - {name: front_door, kind: box, center: [1.3, 7.72], size: [0.9, 0.04, 2.0], color: [110, 75, 45]}

objects:
  # kitchen: sink, microwave, toaster; knives hidden behind bottles (thesis figure 7.21).
  # The bottles stand a bottle's width apart: from the dining area and the room's middle
  # (beyond the knife's 1.6 m detection range) nothing detects them; from the front of the
  # counter each knife shows between them, at most 0.43 per image and above 0.3 from 17
  # free poses (about 0.1 m apart). Until 2026-12-17 the knives lay behind a closed row
  # (0.01-0.03 m gaps) at (0.15, 1.55) and (0.19, 1.6): at most 0.21 per image, above 0.1
  # from 7 and 18 of those poses, above 0.3 from none, against 7.3's "reliable detected
  # objects" that the thesis' robot found "most of the time quickly" (settings 5 and 6);
  # docs/evaluation.md, "The knives' layout".
  - {name: sink_1, class: sink, on_top_of: counter_sink, position: [0.36, 1.0], size: [0.45, 0.5, 0.05]}
  - {name: microwave_1, class: microwave, on_top_of: counter_stove, position: [0.36, 2.85], yaw: 90}
  - {name: toaster_1, class: toaster, on_top_of: counter_sink, position: [0.4, 0.92], yaw: 90}
  - {name: knife_1, class: knife, on_top_of: counter_sink, position: [0.15, 1.5], yaw: 90}
  - {name: knife_2, class: knife, on_top_of: counter_sink, position: [0.19, 1.7], yaw: 95}
  - {name: bottle_1, class: bottle, on_top_of: counter_sink, position: [0.36, 1.34]}
  - {name: bottle_2, class: bottle, on_top_of: counter_sink, position: [0.37, 1.55]}
  - {name: bottle_3, class: bottle, on_top_of: counter_sink, position: [0.35, 1.76]}
  - {name: bottle_4, class: bottle, on_top_of: counter_sink, position: [0.40, 1.88], size: [0.07, 0.07, 0.25]}
  - {name: bowl_kitchen, class: bowl, on_top_of: counter_stove, position: [0.45, 3.1]}
  - {name: cup_kitchen, class: cup, on_top_of: counter_sink, position: [0.5, 1.9]}
  # dining table: the spoon lies between bowls and cups
  - {name: spoon_1, class: spoon, on_top_of: dining_table, position: [3.52, 1.78], yaw: 10}
  - {name: bowl_1, class: bowl, on_top_of: dining_table, position: [3.4, 1.55]}
  - {name: bowl_2, class: bowl, on_top_of: dining_table, position: [2.9, 1.7]}
  - {name: cup_1, class: cup, on_top_of: dining_table, position: [3.7, 1.6]}
  - {name: cup_2, class: cup, on_top_of: dining_table, position: [3.1, 1.35]}
  - {name: fork_1, class: fork, on_top_of: dining_table, position: [2.75, 1.45], yaw: 90}
  - {name: vase_1, class: vase, on_top_of: dining_table, position: [3.25, 1.9]}
  - {name: wine_glass_1, class: wine glass, on_top_of: dining_table, position: [3.85, 1.85]}
  # living area: the remote lies on the coffee table between books and a cup
  - {name: remote_1, class: remote, on_top_of: coffee_table, position: [5.62, 1.82], yaw: 20}
  - {name: book_1, class: book, on_top_of: coffee_table, position: [5.4, 1.7]}
  - {name: book_2, class: book, on_top_of: coffee_table, position: [5.42, 1.72], size: [0.2, 0.15, 0.03]}
  - {name: cup_3, class: cup, on_top_of: coffee_table, position: [6.1, 1.65]}
  - {name: potted_plant_1, class: potted plant, on_top_of: coffee_table, position: [6.2, 1.85], size: [0.2, 0.2, 0.3]}
  - {name: potted_plant_2, class: potted plant, position: [6.75, 4.65, 0.0], size: [0.35, 0.35, 0.9]}
  - {name: clock_1, class: clock, position: [2.0, 0.1, 1.6], size: [0.3, 0.05, 0.3]}
  - {name: book_shelf_1, class: book, position: [6.8, 2.7, 0.42], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: book_shelf_2, class: book, position: [6.8, 2.76, 0.42], size: [0.22, 0.04, 0.28], yaw: 90}
  - {name: book_shelf_3, class: book, position: [6.8, 3.2, 1.0], size: [0.22, 0.05, 0.25], yaw: 90}
  - {name: vase_shelf, class: vase, position: [6.8, 3.3, 1.42]}
  # bedroom
  - {name: clock_2, class: clock, on_top_of: nightstand, position: [3.6, 8.75], size: [0.12, 0.06, 0.12]}
  - {name: book_3, class: book, on_top_of: nightstand, position: [3.55, 8.6]}
  - {name: teddy_bear_1, class: teddy bear, on_top_of: bed, position: [4.2, 8.6]}
  - {name: potted_plant_3, class: potted plant, on_top_of: dresser, position: [6.4, 5.3], size: [0.2, 0.2, 0.35]}
  - {name: book_4, class: book, on_top_of: dresser, position: [5.6, 5.3]}
  - {name: suitcase_1, class: suitcase, position: [5.0, 5.3, 0.0], yaw: 0}
  # office corner: the mouse lies beside the keyboard, next to books and a cup
  - {name: laptop_1, class: laptop, on_top_of: desk, position: [6.7, 8.5], yaw: 90}
  - {name: monitor_1, class: tv, on_top_of: desk, position: [6.85, 7.95], size: [0.55, 0.06, 0.38], yaw: 90}
  - {name: keyboard_1, class: keyboard, on_top_of: desk, position: [6.58, 7.95], yaw: 90}
  - {name: mouse_1, class: mouse, on_top_of: desk, position: [6.55, 7.55], yaw: 90}
  - {name: book_5, class: book, on_top_of: desk, position: [6.72, 7.55]}
  - {name: cup_4, class: cup, on_top_of: desk, position: [6.45, 7.5]}
  - {name: backpack_1, class: backpack, position: [6.7, 7.1, 0.0]}
  # anteroom
  - {name: umbrella_1, class: umbrella, position: [2.1, 5.45, 0.0]}
  - {name: handbag_1, class: handbag, on_top_of: bench, position: [0.26, 7.4], yaw: 90}
  - {name: vase_2, class: vase, on_top_of: shoe_cabinet, position: [0.26, 5.8]}
  - {name: backpack_2, class: backpack, position: [0.3, 5.3, 0.0]}

start_poses:
  # name: [x, y, yaw deg]; 1 in the middle of home1, 2 in the anteroom home3, 3 in home2
  "1": [3.6, 3.05, 0]
  "2": [1.3, 6.4, -90]
  "3": [4.4, 6.2, 0]

settings:
  # thesis table 7.3: setting -> start pose, searched object, its location
  "1": {object: remote, start: "1", target: remote_1, likely: [living_room, hotel_room, home_office]}
  "2": {object: remote, start: "3", target: remote_1, likely: [living_room, hotel_room, home_office]}
  "3": {object: mouse, start: "1", target: mouse_1, likely: [home_office]}
  "4": {object: mouse, start: "3", target: mouse_1, likely: [home_office]}
  "5": {object: knife, start: "1", target: knife_1, likely: [kitchen, kitchenette, dining_room]}
  "6": {object: knife, start: "2", target: knife_1, likely: [kitchen, kitchenette, dining_room]}
  "7": {object: spoon, start: "1", target: spoon_1, likely: [kitchen, kitchenette, dining_room]}
  "8": {object: spoon, start: "2", target: spoon_1, likely: [kitchen, kitchenette, dining_room]}
