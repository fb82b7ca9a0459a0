x: &a [1, 2, 3]
components:
  - {name: a, type: fuzz, params: {list: *a, need: *a, mode: [a]}}
