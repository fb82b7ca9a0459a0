host: {pace: -3, clock_period: .nan}
components:
  - {name: a, type: fuzz, params: {rate: 1e12, need: x}}
