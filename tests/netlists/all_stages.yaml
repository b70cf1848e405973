# needs: mass.point2 spring.linear gain
# stage: model
# Errors in every stage that `check` runs, all reported in one pass (issue 19 item 5: a file with
# 7 errors needed 5 runs). What depends on an object in error is not told again: brg (unknown
# type) is still connected and recorded, and no net's mass is judged after the connection error.
netlist: 1
parameters:
  k0: 1e4 N/m
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg, mass: 2 kg}}
  - {name: k, type: spring.linear, params: {kxx: -5 N/m, kyy: $k0, cxx: 3 kg}}
  - {name: brg, type: bearing.bal}
  - {name: g, type: gain, params: {k: 2}}
connections:
  - [m.p, k.a, brg.inner]
  - [ground, k.b, m.q]
signals:
  - [nosuch.x, g.u]
  - [m.x, g.v]
analyses:
  - {name: t, type: transient, speed: 0 rad/s, outputs: [m.x, m.z, brg.x], file: ../t.csv}
  - {name: u, type: modal, speeds: [1 rad/s], modes: 0}
