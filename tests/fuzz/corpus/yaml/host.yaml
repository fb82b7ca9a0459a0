host: {name: r, domain_id: 3, clock: sim, pace: 1.5, clock_period: 0.1, seed: 7,
       on_failure: stop, dds: {enabled: false, localhost_only: true, peers: [10.0.0.2]}, profile: true}
components:
  - name: a
    type: fuzz
    params: {rate: 20, count: 4, on: false, path: p, mode: b,
             list: [0.5, 2], big: 12345678901, map: {x: 1}, need: here}
    remaps: {a: b}
  - {name: b, type: fuzz, enabled: false}
