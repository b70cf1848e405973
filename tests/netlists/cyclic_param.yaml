# needs: mass.point2
netlist: 1
parameters:
  a: $b
  b: $c
  c: $a
  d: $d
  k: 1e6 N/m
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
