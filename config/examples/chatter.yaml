# Smallest useful host: a talker and a listener in one process, lockstep sim clock.
host:
  name: chatter
  clock: sim
  dds: false
components:
  - name: talker
    type: talker
    params: {rate: 20, size: 1024}
  - name: listener
    type: listener
    params: {out: /tmp/peral_chatter.txt}
