name: x
floor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}
objects:
  - mesh: {file: meshes/trolley.obj, position: [1, 1, 0], yaw_deg: 15, scale: 2}
