# courtyard: an outdoor courtyard of 24 x 20 m between building facades with windows, open to
# the sky (which returns nothing), with trees, benches and a glass door.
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
walk:
  waypoints: [4, 4, 12, 2.5, 20, 5, 21, 12, 15, 17, 8, 16, 3, 10]
  height_m: 1.4
