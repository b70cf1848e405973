# needs: mass.point2
# apply: local
netlist: 1
blocks:
  - {name: brg_l, type: mass.point2, params: {clearance: -30 um, poisson: 0.5, k: -1 N/m}}
  - {name: brg_r, type: mass.point2, params: {clearance: 0, poisson: -0.1, count: 0}}
  - {name: brg_x, type: mass.point2, params: {clearance: 1 mm, count: 2.5}}
  - {name: brg_y, type: mass.point2, params: {poisson: 0.25}}
