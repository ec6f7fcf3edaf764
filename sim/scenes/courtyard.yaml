# courtyard: an outdoor courtyard of 24 x 20 m between building facades with windows, open to
# the sky (which returns nothing), with trees, benches and a glass door. The facades have what
# real ones have: pilasters, window sills, a plinth and drainpipes, whose sides face along the
# walls (a perfectly flat facade would leave a LiDAR nothing to place itself along it).
scene: courtyard
description: 24 x 20 m courtyard, 9 m facades with glass, open sky.
materials:
  - {name: paving, colour: [0.6, 0.58, 0.55], pattern: bricks, scale_m: 0.4, contrast: 0.3, reflectivity: 0.4}
  - {name: facade, colour: [0.8, 0.7, 0.6], pattern: bricks, scale_m: 0.5, contrast: 0.35, reflectivity: 0.55}
  - {name: window, kind: glass, colour: [0.35, 0.45, 0.55], pattern: plain, lidar: transparent, reflectance: 0.45, reflectivity: 0.05}
  - {name: bark, colour: [0.4, 0.3, 0.2], pattern: stripes, scale_m: 0.05, contrast: 0.4, reflectivity: 0.3}
  - {name: foliage, colour: [0.25, 0.5, 0.2], pattern: noise, scale_m: 0.05, contrast: 0.5, reflectivity: 0.25}
  - {name: bench, colour: [0.65, 0.45, 0.25], pattern: stripes, scale_m: 0.06, contrast: 0.3, reflectivity: 0.45}
  - {name: metal, kind: glossy, colour: [0.3, 0.3, 0.32], pattern: noise, scale_m: 0.1, contrast: 0.1, specular: 0.7, shininess: 50, reflectivity: 0.8}
shapes:
  - {type: room, min: [0, 0, 0], max: [24, 20, 9], floor_material: paving, wall_material: facade, open_top: true}
  # windows: panes a hand's breadth in front of the facade (the beam goes through to the wall)
  - {type: rectangle, corner: [3, 0.1, 1.2], edge_u: [2, 0, 0], edge_v: [0, 0, 1.5], material: window}
  - {type: rectangle, corner: [9, 0.1, 1.2], edge_u: [2, 0, 0], edge_v: [0, 0, 1.5], material: window}
  - {type: rectangle, corner: [15, 0.1, 4.5], edge_u: [2, 0, 0], edge_v: [0, 0, 1.5], material: window}
  - {type: rectangle, corner: [23.9, 5, 1.2], edge_u: [0, 2, 0], edge_v: [0, 0, 1.5], material: window}
  - {type: rectangle, corner: [23.9, 12, 4.5], edge_u: [0, 2, 0], edge_v: [0, 0, 1.5], material: window}
  - {type: rectangle, corner: [10, 19.9, 0], edge_u: [2, 0, 0], edge_v: [0, 0, 2.4], material: window}   # glass door
  - {type: cylinder, base: [7, 7, 0], radius: 0.25, height: 3, material: bark}
  - {type: sphere, centre: [7, 7, 4.2], radius: 1.6, material: foliage}
  - {type: cylinder, base: [17, 13, 0], radius: 0.3, height: 3.2, material: bark}
  - {type: sphere, centre: [17, 13, 4.6], radius: 1.9, material: foliage}
  - {type: box, centre: [12, 5, 0.25], size: [2, 0.5, 0.5], material: bench}
  - {type: box, centre: [5, 15, 0.25], size: [0.5, 2, 0.5], material: bench}
  - {type: cylinder, base: [20, 4, 0], radius: 0.08, height: 4, material: metal}
  - {type: box, centre: [12, 12, 0.4], size: [3, 3, 0.8], yaw_deg: 20, material: paving}
  # pilasters, 0.5 m wide and 0.2 m proud of the facade, between the windows
  - {type: box, centre: [7, 0.1, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [13, 0.1, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [19.5, 0.1, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [23.9, 3.5, 4.5], size: [0.2, 0.5, 9], material: facade}
  - {type: box, centre: [23.9, 9.5, 4.5], size: [0.2, 0.5, 9], material: facade}
  - {type: box, centre: [23.9, 16.5, 4.5], size: [0.2, 0.5, 9], material: facade}
  - {type: box, centre: [5, 19.9, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [15, 19.9, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [20, 19.9, 4.5], size: [0.5, 0.2, 9], material: facade}
  - {type: box, centre: [0.1, 4, 4.5], size: [0.2, 0.5, 9], material: facade}
  - {type: box, centre: [0.1, 10, 4.5], size: [0.2, 0.5, 9], material: facade}
  - {type: box, centre: [0.1, 16, 4.5], size: [0.2, 0.5, 9], material: facade}
  # window sills, 12 cm deep, under the panes
  - {type: box, centre: [4, 0.06, 1.15], size: [2.3, 0.12, 0.1], material: paving}
  - {type: box, centre: [10, 0.06, 1.15], size: [2.3, 0.12, 0.1], material: paving}
  - {type: box, centre: [16, 0.06, 4.45], size: [2.3, 0.12, 0.1], material: paving}
  - {type: box, centre: [23.94, 6, 1.15], size: [0.12, 2.3, 0.1], material: paving}
  - {type: box, centre: [23.94, 13, 4.45], size: [0.12, 2.3, 0.1], material: paving}
  # drainpipes in the corners and a plinth planter by the east facade
  - {type: cylinder, base: [0.3, 0.3, 0], radius: 0.06, height: 9, material: metal}
  - {type: cylinder, base: [23.7, 0.3, 0], radius: 0.06, height: 9, material: metal}
  - {type: cylinder, base: [23.7, 19.7, 0], radius: 0.06, height: 9, material: metal}
  - {type: cylinder, base: [0.3, 19.7, 0], radius: 0.06, height: 9, material: metal}
  - {type: box, centre: [23.2, 1.5, 0.3], size: [1.2, 1.2, 0.6], material: paving}
walk:
  waypoints: [4, 4, 12, 2.5, 20, 5, 21, 12, 15, 17, 8, 16, 3, 10]
  height_m: 1.4
