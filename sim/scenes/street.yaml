# street: a 200 m street between two rows of building facades, open to the sky, with
# pilasters, doorways, parked cars, lamp posts and trees. Long enough that a walk along it leaves
# the LIO's 60 m local map behind: the scene of the long-session memory benchmark.
scene: street
description: 200 x 14 m street between 12 m facades; parked cars, lamp posts, trees.
materials:
  - {name: asphalt, colour: [0.3, 0.3, 0.32], pattern: noise, scale_m: 0.2, contrast: 0.25, reflectivity: 0.25}
  - {name: facade, colour: [0.78, 0.72, 0.64], pattern: bricks, scale_m: 0.5, contrast: 0.3, reflectivity: 0.55}
  - {name: door, colour: [0.45, 0.3, 0.2], pattern: stripes, scale_m: 0.05, contrast: 0.2, reflectivity: 0.45}
  - {name: car, kind: glossy, colour: [0.5, 0.1, 0.1], pattern: plain, specular: 0.6, shininess: 40, reflectivity: 0.6}
  - {name: metal, kind: glossy, colour: [0.3, 0.3, 0.32], pattern: noise, scale_m: 0.1, contrast: 0.1, specular: 0.7, shininess: 50, reflectivity: 0.8}
  - {name: bark, colour: [0.4, 0.3, 0.2], pattern: stripes, scale_m: 0.05, contrast: 0.4, reflectivity: 0.3}
  - {name: foliage, colour: [0.25, 0.5, 0.2], pattern: noise, scale_m: 0.05, contrast: 0.5, reflectivity: 0.25}
shapes:
  - {type: room, min: [0, 0, 0], max: [200, 14, 12], floor_material: asphalt, wall_material: facade, open_top: true}
  # pilasters, 0.6 m wide and 0.25 m proud, every 10 m on both sides (offset by 5 m)
  - {type: box, centre: [10, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [5, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [20, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [15, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [30, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [25, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [40, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [35, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [50, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [45, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [60, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [55, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [70, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [65, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [80, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [75, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [90, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [85, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [100, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [95, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [110, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [105, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [120, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [115, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [130, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [125, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [140, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [135, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [150, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [145, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [160, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [155, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [170, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [165, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [180, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [175, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [190, 0.125, 6.0], size: [0.6, 0.25, 12], material: facade}
  - {type: box, centre: [185, 13.875, 6.0], size: [0.6, 0.25, 12], material: facade}
  # doors, 5 cm proud of the facade
  - {type: box, centre: [15, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [23, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [35, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [43, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [55, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [63, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [75, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [83, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [95, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [103, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [115, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [123, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [135, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [143, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [155, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [163, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [175, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [183, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [195, 0.025, 1.1], size: [1.2, 0.05, 2.2], material: door}
  - {type: box, centre: [203, 13.975, 1.1], size: [1.2, 0.05, 2.2], material: door}
  # parked cars along the south kerb, lamp posts along the north one
  - {type: box, centre: [22, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [47, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [64, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [91, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [118, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [137, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [163, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: box, centre: [181, 1.6, 0.75], size: [4.2, 1.8, 1.5], material: car}
  - {type: cylinder, base: [12, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [37, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [62, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [87, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [112, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [137, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [162, 12.8, 0], radius: 0.09, height: 5, material: metal}
  - {type: cylinder, base: [187, 12.8, 0], radius: 0.09, height: 5, material: metal}
  # the dead ends: facades across the street with pilasters and a doorway
  - {type: box, centre: [0.125, 3.5, 6], size: [0.25, 0.6, 12], material: facade}
  - {type: box, centre: [0.125, 10.5, 6], size: [0.25, 0.6, 12], material: facade}
  - {type: box, centre: [0.025, 7, 1.1], size: [0.05, 1.2, 2.2], material: door}
  - {type: box, centre: [199.875, 3.5, 6], size: [0.25, 0.6, 12], material: facade}
  - {type: box, centre: [199.875, 10.5, 6], size: [0.25, 0.6, 12], material: facade}
  - {type: box, centre: [199.975, 7, 1.1], size: [0.05, 1.2, 2.2], material: door}
  # trees
  - {type: cylinder, base: [35, 11.5, 0], radius: 0.25, height: 3, material: bark}
  - {type: sphere, centre: [35, 11.5, 4.3], radius: 1.7, material: foliage}
  - {type: cylinder, base: [105, 11.5, 0], radius: 0.25, height: 3, material: bark}
  - {type: sphere, centre: [105, 11.5, 4.3], radius: 1.7, material: foliage}
  - {type: cylinder, base: [155, 11.5, 0], radius: 0.25, height: 3, material: bark}
  - {type: sphere, centre: [155, 11.5, 4.3], radius: 1.7, material: foliage}
walk:
  # a loop down one side of the street and back on the other, waypoints every 6 m (the walk
  # gives every spline segment the same time, so even spacing keeps the pace even)
  waypoints: [8.0, 3.5, 13.97, 3.5, 19.94, 3.5, 25.91, 3.5, 31.87, 3.5, 37.84, 3.5, 43.81, 3.5, 49.78, 3.5, 55.75, 3.5, 61.72, 3.5, 67.69, 3.5, 73.65, 3.5, 79.62, 3.5, 85.59, 3.5, 91.56, 3.5, 97.53, 3.5, 103.5, 3.5, 109.47, 3.5, 115.44, 3.5, 121.4, 3.5, 127.37, 3.5, 133.34, 3.5, 139.31, 3.5, 145.28, 3.5, 151.25, 3.5, 157.22, 3.5, 163.18, 3.5, 169.15, 3.5, 175.12, 3.5, 181.09, 3.5, 187.06, 3.5, 191.47, 6.53, 188.0, 10.5, 182.03, 10.5, 176.06, 10.5, 170.09, 10.5, 164.13, 10.5, 158.16, 10.5, 152.19, 10.5, 146.22, 10.5, 140.25, 10.5, 134.28, 10.5, 128.31, 10.5, 122.35, 10.5, 116.38, 10.5, 110.41, 10.5, 104.44, 10.5, 98.47, 10.5, 92.5, 10.5, 86.53, 10.5, 80.56, 10.5, 74.6, 10.5, 68.63, 10.5, 62.66, 10.5, 56.69, 10.5, 50.72, 10.5, 44.75, 10.5, 38.78, 10.5, 32.82, 10.5, 26.85, 10.5, 20.88, 10.5, 14.91, 10.5, 8.94, 10.5, 4.53, 7.47]
  height_m: 1.4
