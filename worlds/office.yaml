# An office floor: a 20 m corridor along x with rooms on both sides, and a
# second corridor going north from a T-junction, with rooms off its east side.
# Written in the notes' artifacts (§6.1.2): the corridors, the junction and
# the doors make the walls and their openings; plain walls close the rooms.
# Map frame: origin mid-corridor, x east, y north. SI units.
name: office
surfaces:
  tile: {friction: 0.9}
  carpet: {friction: 0.75}
floor:
  surface: tile
  regions:                      # the rooms north of the main corridor are carpeted
    - {surface: carpet, min: [-10.0, 1.05], max: [5.0, 5.0]}
artifact_walls: {thickness: 0.1, height: 0.6}
artifacts:
  - {name: main_corridor, kind: corridor, pose: [0.0, 0.0, 0.0], width: 2.0, length: 20.0}
  - {name: north_corridor, kind: corridor, pose: [6.0, 5.5, 1.5707963], width: 2.0, length: 11.0}
  - {name: junction_1, kind: junction, pose: [6.0, 0.0, 0.0], width: 2.0}
  # Doors of the rooms north of the main corridor (x -10..-5, -5..0, 0..5).
  - {name: door_1, kind: door, pose: [-7.5, 1.0, 0.0], width: 0.9}
  - {name: door_2, kind: door, pose: [-2.5, 1.0, 0.0], width: 0.9}
  - {name: door_3, kind: door, pose: [2.5, 1.0, 0.0], width: 0.9}
  # South of it (x -10..-3, -3..4).
  - {name: door_4, kind: door, pose: [-6.5, -1.0, 0.0], width: 0.9}
  - {name: door_5, kind: door, pose: [0.5, -1.0, 0.0], width: 0.9}
  # East of the north corridor (y 2..6, 6..10).
  - {name: door_6, kind: door, pose: [7.0, 4.0, 1.5707963], width: 0.9}
  - {name: door_7, kind: door, pose: [7.0, 8.0, 1.5707963], width: 0.9}
  - {name: coffee_machine, kind: point, pose: [-3.0, 4.2, -1.5707963]}
walls:
  # Corridor ends.
  - {from: [-10.0, -1.0], to: [-10.0, 1.0]}
  - {from: [10.0, -1.0], to: [10.0, 1.0]}
  - {from: [5.0, 11.0], to: [7.0, 11.0]}
  # North rooms (the north corridor's west wall closes the third on the east).
  - {from: [-10.0, 1.0], to: [-10.0, 5.0]}
  - {from: [-5.0, 1.0], to: [-5.0, 5.0]}
  - {from: [0.0, 1.0], to: [0.0, 5.0]}
  - {from: [-10.0, 5.0], to: [5.0, 5.0]}
  # South rooms.
  - {from: [-10.0, -1.0], to: [-10.0, -5.0]}
  - {from: [-3.0, -1.0], to: [-3.0, -5.0]}
  - {from: [4.0, -1.0], to: [4.0, -5.0]}
  - {from: [-10.0, -5.0], to: [4.0, -5.0]}
  # East rooms off the north corridor.
  - {from: [7.0, 2.0], to: [11.0, 2.0]}
  - {from: [7.0, 6.0], to: [11.0, 6.0]}
  - {from: [7.0, 10.0], to: [11.0, 10.0]}
  - {from: [11.0, 2.0], to: [11.0, 10.0]}
boxes:
  - {center: [-7.0, 3.5], size: [1.2, 0.6, 0.75]}    # desks
  - {center: [-2.0, 3.8], size: [1.2, 0.6, 0.75]}
  - {center: [2.0, -3.5], size: [1.6, 0.8, 0.75]}
  - {center: [9.5, 8.5], size: [0.8, 0.8, 1.2]}      # a cabinet
