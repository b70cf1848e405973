# needs: mass.point2
# apply: local
netlist: 1
parameters:
  K: 30 N
blocks:
  - {name: brg_l, type: mass.point2, params: {clearance: 30 N, k: $K, current: 0.3 A/m}}
  - {name: brg_r, type: mass.point2, params: {clearance: 30, count: 2 m, k: [1, 2]}}
