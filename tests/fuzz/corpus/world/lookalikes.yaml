# Look-alikes: a 12 x 10 m hall with one lying dummy (the ground target) among objects of about
# a person's size that are not people (issue 15): a bench-like box 1.7 x 0.4 x 0.25 m, a low
# bench on legs, a rolled carpet 1.8 m x 0.3 m, three sofa cushions in a row, one cushion and a
# duffel bag. Everything lies 2.0-2.6 m from (0, 0), the centre of the 1.3 m loop that
# config/experiments/ground_target.yaml drives, so each is seen from 0.8-3.9 m.
# Must be confirmed: the dummy. Must not: everything else.
name: lookalikes
description: Hall with a lying dummy among person-sized look-alikes (bench, carpet, cushions, bag).
floor: {x: [-6.0, 6.0], y: [-5.0, 5.0]}
ceiling: 3.0
boundary_walls: {height: 3.0, thickness: 0.15}
start: [0.0, -1.3, 0]
stations:
  - [-3.0, -2.5, 1.5]
  - [3.0, -2.5, 1.5]
  - [-3.0, 2.5, 1.5]
  - [3.0, 2.5, 1.5]
  - [0.0, 0.0, 1.5]
objects:
  # the ground target, head towards +y; centroid (2.41, 0.57, 0.11), 1.68 x 0.59 x 0.22 m
  - dummy: {pose: [2.4, 0.6, 100], length: 1.75, material: skin_clothing, category: target}
  # bench-like box (a low storage bench / step): the issue's 1.7 x 0.4 x 0.25 m
  - box: {center: [-2.4, 0.4, 0.125], size: [1.7, 0.4, 0.25], yaw_deg: 85, name: bench_box, material: wood, category: furniture}
  # low bench on legs: 1.7 x 0.4 m seat 0.3 m above the floor, free space under it
  - table: {center: [0.2, 2.5], size: [1.7, 0.4], height: 0.3, leg_radius: 0.025, yaw_deg: 5, name: low_bench, material: wood, category: furniture}
  # rolled carpet, 1.8 m long, 0.3 m across (mesh: horizontal cylinder)
  - mesh: {file: meshes/rolled_carpet.obj, position: [-0.6, -2.5, 0.0], yaw_deg: 15, name: rolled_carpet, material: fabric, category: low_object}
  # three 0.6 x 0.6 x 0.15 m sofa seat cushions in a row (1 cm apart): 1.82 x 0.6 m
  - box: {center: [-2.331, 1.469, 0.075], size: [0.6, 0.6, 0.15], yaw_deg: -45, name: cushion, material: fabric, category: low_object}
  - box: {center: [-1.9, 1.9, 0.075], size: [0.6, 0.6, 0.15], yaw_deg: -45, name: cushion, material: fabric, category: low_object}
  - box: {center: [-1.469, 2.331, 0.075], size: [0.6, 0.6, 0.15], yaw_deg: -45, name: cushion, material: fabric, category: low_object}
  # one thicker cushion and a duffel bag (0.6 m x 0.3 m cylinder)
  - box: {center: [1.7, 2.1, 0.09], size: [0.6, 0.6, 0.18], yaw_deg: 20, name: cushion, material: fabric, category: low_object}
  - mesh: {file: meshes/duffel_bag.obj, position: [1.9, -1.9, 0.0], yaw_deg: 60, name: duffel_bag, material: fabric, category: low_object}
