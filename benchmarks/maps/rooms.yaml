name: rooms
description: imported occupancy map, 64 × 64 cells of 1
robot: {kind: point, radius: 0.0}
bounds:
- [0.0, 64.0]
- [0.0, 64.0]
obstacles:
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 63.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [56.5, 63.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [48.5, 62.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 62.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [40.5, 62.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [16.5, 62.5, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [32.5, 62.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [24.5, 58.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [56.5, 58.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 57.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [8.5, 57.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [40.5, 57.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [16.5, 57.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [32.5, 56.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [32.0, 55.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [16.0, 55.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [55.5, 55.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [62.5, 55.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [1.0, 55.5, 0.0]
- type: box
  size: [8.0, 1.0, 2.0]
  pose:
    xyz: [40.0, 55.5, 0.0]
- type: box
  size: [8.0, 1.0, 2.0]
  pose:
    xyz: [24.0, 55.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 55.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 55.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 54.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 54.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [48.5, 53.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 53.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [56.5, 53.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [40.5, 53.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [54.0, 50.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [16.5, 50.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 49.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 49.0, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [45.0, 48.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 48.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 48.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [56.5, 48.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [40.5, 48.5, 0.0]
- type: box
  size: [8.0, 1.0, 2.0]
  pose:
    xyz: [16.0, 47.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [1.5, 47.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [33.5, 47.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [25.5, 47.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [40.5, 47.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [54.5, 47.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [62.0, 47.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [7.5, 47.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [46.5, 47.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 46.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 46.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [56.5, 46.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [40.5, 46.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [16.5, 45.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [30.0, 44.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [24.5, 42.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [8.5, 42.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 41.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 41.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [56.5, 41.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [40.5, 41.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 40.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [25.0, 39.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [2.0, 39.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [31.5, 39.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 39.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 39.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [47.0, 39.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [62.0, 39.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [38.5, 39.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [55.0, 39.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 38.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [32.5, 38.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 38.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [52.0, 38.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [16.5, 38.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 37.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [56.5, 37.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [40.5, 37.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [48.5, 33.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 33.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [32.5, 33.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [16.5, 33.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 32.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [56.5, 32.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [40.5, 32.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [40.0, 31.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [1.5, 31.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 31.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [55.5, 31.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [62.5, 31.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [33.0, 31.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [47.5, 31.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [15.0, 31.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [7.5, 31.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 30.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 30.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [48.5, 29.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 29.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 26.5, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [32.5, 26.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [56.5, 26.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [40.5, 26.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 25.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [17.0, 25.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 24.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 24.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [32.5, 23.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [49.0, 23.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 23.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [62.5, 23.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [1.0, 23.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [7.5, 23.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [56.5, 23.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [15.5, 23.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [40.0, 23.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 22.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 22.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 22.0, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [54.0, 22.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [40.5, 22.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [32.5, 21.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [56.5, 21.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [16.5, 21.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 17.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 17.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 17.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [40.5, 17.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [32.5, 16.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [56.5, 16.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 16.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [32.5, 15.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [63.5, 15.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [16.0, 15.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 15.5, 0.0]
- type: box
  size: [2.0, 1.0, 2.0]
  pose:
    xyz: [1.0, 15.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [57.0, 15.5, 0.0]
- type: box
  size: [6.0, 1.0, 2.0]
  pose:
    xyz: [40.0, 15.5, 0.0]
- type: box
  size: [8.0, 1.0, 2.0]
  pose:
    xyz: [24.0, 15.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 15.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 14.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [40.5, 14.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 14.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 14.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 14.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 13.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [41.0, 12.0, 0.0]
- type: box
  size: [3.0, 2.0, 2.0]
  pose:
    xyz: [55.5, 11.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 9.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [16.5, 9.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [40.5, 9.5, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [48.5, 9.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [32.5, 9.0, 0.0]
- type: box
  size: [1.0, 2.0, 2.0]
  pose:
    xyz: [56.5, 9.0, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 8.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [0.5, 7.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [15.5, 7.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [33.5, 7.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [41.0, 7.5, 0.0]
- type: box
  size: [5.0, 1.0, 2.0]
  pose:
    xyz: [55.5, 7.5, 0.0]
- type: box
  size: [3.0, 1.0, 2.0]
  pose:
    xyz: [62.5, 7.5, 0.0]
- type: box
  size: [8.0, 1.0, 2.0]
  pose:
    xyz: [24.0, 7.5, 0.0]
- type: box
  size: [7.0, 1.0, 2.0]
  pose:
    xyz: [7.5, 7.5, 0.0]
- type: box
  size: [4.0, 1.0, 2.0]
  pose:
    xyz: [48.0, 7.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [8.5, 6.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 6.5, 0.0]
- type: box
  size: [2.0, 2.0, 2.0]
  pose:
    xyz: [1.0, 6.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [48.5, 5.5, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [24.5, 5.5, 0.0]
- type: box
  size: [3.0, 2.0, 2.0]
  pose:
    xyz: [17.5, 2.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [32.5, 2.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [56.5, 2.0, 0.0]
- type: box
  size: [1.0, 4.0, 2.0]
  pose:
    xyz: [40.5, 2.0, 0.0]
- type: box
  size: [1.0, 3.0, 2.0]
  pose:
    xyz: [8.5, 1.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [48.5, 0.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [24.5, 0.5, 0.0]
- type: box
  size: [1.0, 1.0, 2.0]
  pose:
    xyz: [16.5, 0.5, 0.0]
oracle: {nodes_per_axis: 128, paths: 20000}
