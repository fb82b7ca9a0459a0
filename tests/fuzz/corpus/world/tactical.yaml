# Tactical training centre: 16 x 12 m hall with barriers, crates, a 14 deg ramp onto a
# platform and a lying human dummy (the ground target).
name: tactical
description: Tactical hall with obstacles, a 14 deg ramp and a lying dummy.
# Materials / categories: defaults per primitive (config/worlds/README.md), set below where needed.
floor: {x: [-8.0, 8.0], y: [-6.0, 6.0], material: concrete}
ceiling: 5.0
boundary_walls: {height: 5.0, thickness: 0.2, material: concrete}
start: [-6.5, -4.5, 30]
stations:
  - [-4.0, -3.0, 1.6]
  - [4.0, -3.0, 1.6]
  - [-4.0, 3.0, 1.6]
  - [4.0, 3.0, 1.6]
  - [0.0, 0.0, 1.6]
objects:
  # the ramp: 2.4 m long at 14 deg (0.60 m rise) onto a 2 m platform, rising towards +x
  - ramp: {foot: [-2.0, -3.5], yaw_deg: 0, length: 2.4, width: 1.5, angle_deg: 14, platform: 2.0}
  # barriers (plywood partitions: obstacles, not the hall's envelope) and cover
  - wall: {from: [-5.0, 0.5], to: [-2.0, 0.5], height: 1.2, thickness: 0.2, name: barrier, material: wood, category: furniture}
  - wall: {from: [1.0, 2.0], to: [1.0, 5.0], height: 1.2, thickness: 0.2, name: barrier, material: wood, category: furniture}
  - wall: {from: [3.0, -1.0], to: [6.0, -1.0], height: 2.2, thickness: 0.15, name: barrier, material: wood, category: furniture}
  - box: {center: [-6.0, 2.5, 0.5], size: [1.0, 1.0, 1.0], yaw_deg: 15, name: crate}
  - box: {center: [-5.2, 3.4, 0.35], size: [0.7, 0.7, 0.7], yaw_deg: -20, name: crate}
  - box: {center: [5.5, 4.0, 0.6], size: [1.2, 0.8, 1.2], name: crate}
  - box: {center: [2.5, -4.5, 0.4], size: [2.0, 0.5, 0.8], name: barricade, material: concrete}
  - cylinder: {center: [-1.0, 3.5], radius: 0.3, height: 1.0, name: barrel}
  - cylinder: {center: [-0.3, 3.9], radius: 0.3, height: 1.0, name: barrel}
  - cylinder: {center: [4.0, 1.5], radius: 0.25, height: 5.0, name: column, material: concrete, category: wall}
  - cylinder: {center: [-4.0, -1.5], radius: 0.25, height: 5.0, name: column, material: concrete, category: wall}
  - box: {center: [6.5, -4.0, 0.15], size: [1.2, 0.8, 0.3], name: pallet}
  # the ground target: a lying human-sized dummy
  - dummy: {pose: [3.2, 2.8, 35], length: 1.75}
