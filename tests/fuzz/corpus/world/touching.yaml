# Touching objects: a lying dummy with a 0.5 m crate against its torso and a 0.45 m box along
# its legs (one connected cluster of voxels, too big and too high for a person), and a
# bench-like box (1.7 x 0.4 x 0.25 m) against a crate: split, the dummy is a person and the
# bench is not. The 1.3 m loop of config/experiments/ground_target.yaml runs around (0, 0).
# Must be confirmed: the dummy. Must not: the bench, the crates, the box.
name: touching
description: Lying dummy touching a crate and a box; a bench touching a crate.
floor: {x: [-5.0, 5.0], y: [-4.0, 4.0]}
ceiling: 3.0
boundary_walls: {height: 3.0, thickness: 0.15}
start: [0.0, -1.3, 0]
stations:
  - [-2.5, -2.0, 1.5]
  - [2.5, -2.0, 1.5]
  - [-2.5, 2.0, 1.5]
  - [2.5, 2.0, 1.5]
  - [0.0, 0.0, 1.5]
objects:
  # the ground target, head towards +y; centroid (2.30, -0.03, 0.11)
  - dummy: {pose: [2.3, 0.0, 90], length: 1.75, material: skin_clothing, category: target}
  # crate against the torso, on the side away from the loop (body frame: x 0.27, y -0.595)
  - box: {center: [2.895, 0.27, 0.25], size: [0.6, 0.6, 0.5], yaw_deg: 90, name: crate, material: wood, category: furniture}
  # box along the legs, same side (body frame: x -0.525, y -0.415), 0.85 x 0.5 x 0.45 m
  - box: {center: [2.715, -0.525, 0.225], size: [0.85, 0.5, 0.45], yaw_deg: 90, name: box, material: plastic, category: furniture}
  # bench-like box against a 0.5 m crate, west of the loop
  - box: {center: [-2.3, 0.0, 0.125], size: [1.7, 0.4, 0.25], yaw_deg: 90, name: bench_box, material: wood, category: furniture}
  - box: {center: [-2.75, 0.2, 0.25], size: [0.5, 0.5, 0.5], yaw_deg: 0, name: crate, material: wood, category: furniture}
