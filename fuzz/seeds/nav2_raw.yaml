image: "maps/floor.pgm"
mode: raw
resolution: 0.1
origin:
  - 1.5
  - -2
  - 0.7853981633974483
negate: 1
occupied_thresh: 0.65
free_thresh: 0.25
