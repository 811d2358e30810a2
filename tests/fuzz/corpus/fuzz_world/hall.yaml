# A 12 m x 12 m hall with a tile floor and nothing in it but its four walls:
# room for UMBmark's 4 m squares either way round. Map frame: origin at the
# hall's centre. SI units.
name: hall
surfaces:
  tile: {friction: 0.9}
floor:
  surface: tile
walls:
  - {from: [-6.0, -6.0], to: [6.0, -6.0], thickness: 0.1, height: 0.6}
  - {from: [6.0, -6.0], to: [6.0, 6.0], thickness: 0.1, height: 0.6}
  - {from: [6.0, 6.0], to: [-6.0, 6.0], thickness: 0.1, height: 0.6}
  - {from: [-6.0, 6.0], to: [-6.0, -6.0], thickness: 0.1, height: 0.6}
