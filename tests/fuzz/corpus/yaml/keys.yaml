components:
  - name: a
    type: fuzz
    params:
      ? [1, 2]
      : 3
      need: .inf
      count: 1e3
