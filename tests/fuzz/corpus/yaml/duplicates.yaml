host: {name: a}
host: {name: b}
components:
  - name: a
    type: fuzz
    params:
      rate: 5
      rate: 6
