# A 20 m long, 2 m wide corridor along x: tile, with a carpeted stretch in the
# middle and a low-friction waxed patch near the far end. SI units.
name: corridor
surfaces:
  tile: {friction: 0.9}
  carpet: {friction: 0.75}
  waxed_tile: {friction: 0.15}
floor:
  surface: tile
  regions:
    - {surface: carpet, min: [6.0, -1.0], max: [10.0, 1.0]}
    - {surface: waxed_tile, min: [15.0, -1.0], max: [16.5, 1.0]}
walls:
  - {from: [-1.0, -1.0], to: [19.0, -1.0]}
  - {from: [-1.0, 1.0], to: [19.0, 1.0]}
  - {from: [-1.0, -1.0], to: [-1.0, 1.0]}
  - {from: [19.0, -1.0], to: [19.0, 1.0]}
boxes:
  - {center: [12.0, 0.7], size: [0.4, 0.4, 0.8]}
