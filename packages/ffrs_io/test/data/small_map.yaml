# 8 x 5 test map, 0.5 m cells; see test_map_io.cpp for the expected blocked cells.
image: small_map.pgm
resolution: 0.5
origin: [-2.0, 1.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
