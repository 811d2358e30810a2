# driftlab map: 424 x 324 cells (occupied 0, free 254, unknown 205)
image: "worlds/office_map.png"
resolution: 0.05
origin: [-10.1, -5.1, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
