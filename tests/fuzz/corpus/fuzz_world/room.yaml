# A 10 m x 8 m room: tile floor with a carpet in one corner, four walls and a
# few boxes. Map frame: origin at the room's centre, x east, y north. SI units.
name: room
surfaces:
  tile: {friction: 0.9}     # tyre rubber on polished tile
  carpet: {friction: 0.75}  # short-pile carpet
floor:
  surface: tile
  regions:
    - {surface: carpet, min: [2.0, 1.5], max: [5.0, 4.0]}
walls:
  - {from: [-5.0, -4.0], to: [5.0, -4.0], thickness: 0.1, height: 0.6}
  - {from: [5.0, -4.0], to: [5.0, 4.0], thickness: 0.1, height: 0.6}
  - {from: [5.0, 4.0], to: [-5.0, 4.0], thickness: 0.1, height: 0.6}
  - {from: [-5.0, 4.0], to: [-5.0, -4.0], thickness: 0.1, height: 0.6}
boxes:
  - {center: [3.5, -2.5], size: [0.6, 0.6, 0.5], yaw: 0.3}
  - {center: [-3.5, 2.5], size: [1.2, 0.5, 0.7]}
  - {center: [-3.8, -2.8], size: [0.5, 0.5, 0.5], yaw: 0.785}
