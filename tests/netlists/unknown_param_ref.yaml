# needs: mass.point2
netlist: 1
parameters:
  current: 0.3 A
  k: $stifness
  stiffness: 1e6 N/m
  bad: 3 furlongs
  big: 1e999 m
blocks:
  - {name: m, type: mass.point2, params: {mass: $mass}}
analyses:
  - {name: t, type: transient, speed: $curent, t_stop: 1 s}
