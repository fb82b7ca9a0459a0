# Lab: ~8 x 6 m room, cluttered — desks, chairs with legs, shelves, equipment.
name: lab
description: Cluttered 8 x 6 m laboratory with desks, chairs, shelves and equipment.
# Materials (reflectivity at 905 nm, sources in config/worlds/README.md) and categories (scoring
# labels) default per primitive; the lines below set them where the default is not the object.
floor: {x: [-4.0, 4.0], y: [-3.0, 3.0], material: floor}
ceiling: 3.0
boundary_walls: {height: 3.0, thickness: 0.15, material: wall}
start: [-2.5, -1.6, 0]          # x, y [m], yaw [deg]
stations:                      # terrestrial scanner heads (tripod), [x, y, z] m
  - [-2.0, 0.0, 1.5]
  - [2.0, 0.2, 1.5]
  - [0.0, -2.0, 1.5]
  - [0.3, 1.25, 1.5]
objects:
  # desks along the north wall and an island in the middle
  - table: {center: [-2.6, 2.45], size: [1.6, 0.8], height: 0.75}
  - table: {center: [-0.8, 2.45], size: [1.6, 0.8], height: 0.75}
  - table: {center: [1.2, 2.45], size: [1.6, 0.8], height: 0.75}
  - table: {center: [0.2, 0.1], size: [1.8, 0.9], height: 0.75, yaw_deg: 8}
  - chair: {center: [-2.6, 1.7], yaw_deg: 90}
  - chair: {center: [-0.7, 1.75], yaw_deg: 80}
  - chair: {center: [1.3, 1.7], yaw_deg: 100}
  - chair: {center: [0.1, -0.75], yaw_deg: 85}
  - chair: {center: [1.4, 0.3], yaw_deg: 185}
  # shelves on the east wall, a cabinet and a server rack
  - box: {center: [3.7, 0.5, 1.0], size: [0.5, 2.0, 2.0], name: shelf, material: wood}
  - box: {center: [3.6, -2.2, 0.6], size: [0.7, 1.0, 1.2], name: cabinet, material: metal, reflectivity: 0.6}  # light-grey powder coat (assumed)
  - box: {center: [-3.6, -2.5, 0.9], size: [0.7, 0.8, 1.8], name: rack, material: metal, reflectivity: 0.1}  # black-painted rack (black paints 0.05-0.1)
  # equipment on the floor: boxes, a bin, a trolley mesh, a pipe
  - box: {center: [-1.2, -2.3, 0.2], size: [0.6, 0.4, 0.4], yaw_deg: 20, name: crate}
  - box: {center: [-0.6, -2.5, 0.15], size: [0.4, 0.4, 0.3], yaw_deg: -10, name: crate}
  - cylinder: {center: [2.3, -1.4], radius: 0.2, height: 0.6, name: bin, material: plastic}
  - cylinder: {center: [-3.0, 0.8], radius: 0.05, height: 3.0, name: pipe}
  - mesh: {file: meshes/trolley.obj, position: [2.6, -2.4, 0.0], yaw_deg: 15, name: trolley, material: metal}
  - box: {center: [0.3, 0.15, 0.9], size: [0.5, 0.35, 0.3], yaw_deg: 8, name: monitor, material: plastic}
