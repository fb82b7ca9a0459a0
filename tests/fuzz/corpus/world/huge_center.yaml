name: x
floor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}
objects:
  - box: {center: [1e300, 0, 0], size: [1, 1, 1]}
