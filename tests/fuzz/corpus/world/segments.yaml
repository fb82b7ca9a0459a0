name: x
floor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}
objects:
  - cylinder: {center: [0, 0], radius: 1, height: 1, segments: 1e12}
  - cylinder: {center: [0, 0], radius: 1, height: 1, segments: 50000000}
