name: x
floor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}
objects:
  - box: {center: [.nan, 0, 0], size: [1, 1, 1]}
