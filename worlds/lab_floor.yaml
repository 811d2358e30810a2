# A laboratory floor in the style of the notes' SRI building: a ring corridor
# round a central block of four offices, its corners L-shaped junctions, and
# labs off the outer side of the north and south corridors. Written in the
# notes' artifacts (§6.1.2). Map frame: origin at the block's centre. SI units.
name: lab_floor
surfaces:
  tile: {friction: 0.9}
  carpet: {friction: 0.75}
floor:
  surface: tile
  regions:
    - {surface: carpet, min: [-7.0, -4.0], max: [7.0, 4.0]}   # the offices
artifact_walls: {thickness: 0.1, height: 0.6}
artifacts:
  - {name: north_corridor, kind: corridor, pose: [0.0, 5.0, 0.0], width: 2.0, length: 16.0}
  - {name: south_corridor, kind: corridor, pose: [0.0, -5.0, 0.0], width: 2.0, length: 16.0}
  - {name: west_corridor, kind: corridor, pose: [-8.0, 0.0, 1.5707963], width: 2.0, length: 10.0}
  - {name: east_corridor, kind: corridor, pose: [8.0, 0.0, 1.5707963], width: 2.0, length: 10.0}
  - {name: northwest, kind: junction, pose: [-8.0, 5.0, 0.0], width: 2.0}
  - {name: northeast, kind: junction, pose: [8.0, 5.0, 0.0], width: 2.0}
  - {name: southwest, kind: junction, pose: [-8.0, -5.0, 0.0], width: 2.0}
  - {name: southeast, kind: junction, pose: [8.0, -5.0, 0.0], width: 2.0}
  # Offices in the central block (x -7..7, y -4..4), two doors north, two south.
  - {name: office_nw_door, kind: door, pose: [-3.5, 4.0, 0.0], width: 0.9}
  - {name: office_ne_door, kind: door, pose: [3.5, 4.0, 0.0], width: 0.9}
  - {name: office_sw_door, kind: door, pose: [-3.5, -4.0, 0.0], width: 0.9}
  - {name: office_se_door, kind: door, pose: [3.5, -4.0, 0.0], width: 0.9}
  # Labs beyond the north and south corridors.
  - {name: lab_north_door, kind: door, pose: [0.0, 6.0, 0.0], width: 1.2}
  - {name: lab_south_door, kind: door, pose: [0.0, -6.0, 0.0], width: 1.2}
  - {name: elevator, kind: point, pose: [-8.0, 0.0, 0.0]}
walls:
  - {from: [0.0, -4.0], to: [0.0, 4.0]}      # the block's inner walls
  - {from: [-7.0, 0.0], to: [7.0, 0.0]}
  - {from: [-6.0, 6.0], to: [-6.0, 10.0]}    # north lab
  - {from: [6.0, 6.0], to: [6.0, 10.0]}
  - {from: [-6.0, 10.0], to: [6.0, 10.0]}
  - {from: [-6.0, -6.0], to: [-6.0, -10.0]}  # south lab
  - {from: [6.0, -6.0], to: [6.0, -10.0]}
  - {from: [-6.0, -10.0], to: [6.0, -10.0]}
boxes:
  - {center: [0.0, 8.5], size: [3.0, 1.0, 0.9]}    # lab benches
  - {center: [0.0, -8.5], size: [3.0, 1.0, 0.9]}
