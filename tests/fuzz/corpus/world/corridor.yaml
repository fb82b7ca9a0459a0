# Corridor: 36 m long, 2 m wide, feature-poor. A few sparse features (door recesses, pillars,
# a fire extinguisher box) keep LiDAR odometry from being fully degenerate along the axis.
name: corridor
description: Long narrow corridor (36 x 2 m between the walls) with sparse doors and pillars.
# Materials / categories: defaults per primitive (config/worlds/README.md), set below where needed.
floor: {x: [0.0, 36.0], y: [-1.5, 1.5], material: floor}   # extends under the side walls into the door recesses
ceiling: 2.6
start: [1.0, 0.0, 0]
stations:
  - [4.0, 0.0, 1.4]
  - [12.0, 0.0, 1.4]
  - [20.0, 0.0, 1.4]
  - [28.0, 0.0, 1.4]
  - [34.0, 0.0, 1.4]
objects:
  # side walls with door gaps (doors recessed 0.3 m) at x = 7, 19 (north) and 13 (south)
  - wall: {from: [0.0, 1.05], to: [6.5, 1.05], height: 2.6}
  - wall: {from: [7.5, 1.05], to: [18.5, 1.05], height: 2.6}
  - wall: {from: [19.5, 1.05], to: [36.0, 1.05], height: 2.6}
  - box: {center: [7.0, 1.35, 1.05], size: [1.1, 0.1, 2.1], name: door}
  - box: {center: [19.0, 1.35, 1.05], size: [1.1, 0.1, 2.1], name: door}
  - wall: {from: [0.0, -1.05], to: [12.5, -1.05], height: 2.6}
  - wall: {from: [13.5, -1.05], to: [28.5, -1.05], height: 2.6}
  - wall: {from: [28.5, -1.05], to: [36.0, -1.05], height: 2.6}
  - box: {center: [13.0, -1.35, 1.05], size: [1.1, 0.1, 2.1], name: door}
  - box: {center: [7.5, 1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  - box: {center: [6.5, 1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  - box: {center: [18.5, 1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  - box: {center: [19.5, 1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  - box: {center: [12.5, -1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  - box: {center: [13.5, -1.25, 1.3], size: [0.1, 0.4, 2.6], name: jamb, material: wall, category: wall}
  # end walls
  - wall: {from: [-0.05, -1.1], to: [-0.05, 1.1], height: 2.6}
  - wall: {from: [36.05, -1.1], to: [36.05, 1.1], height: 2.6}
  # pilasters and small fixtures
  - box: {center: [10.0, 0.9, 1.3], size: [0.3, 0.2, 2.6], name: pilaster, material: wall, category: wall}
  - box: {center: [24.0, -0.9, 1.3], size: [0.3, 0.2, 2.6], name: pilaster, material: wall, category: wall}
  - box: {center: [31.0, 0.9, 1.3], size: [0.3, 0.2, 2.6], name: pilaster, material: wall, category: wall}
  - box: {center: [16.0, -0.93, 1.0], size: [0.25, 0.15, 0.5], name: extinguisher_box, material: metal, reflectivity: 0.8}  # red paint is bright at 905 nm (assumed 0.8)
  - cylinder: {center: [26.5, 0.85], radius: 0.15, height: 0.7, name: bin, material: plastic}
  - box: {center: [33.0, -0.8, 0.45], size: [0.6, 0.35, 0.9], name: radiator, material: metal, reflectivity: 0.7}  # white-painted steel (assumed)
