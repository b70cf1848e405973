# needs: mass.point2
# apply: local
netlist: 1
blocks:
  - {name: brg_l, type: mass.point2, params: {clearence: 30 um, clearance: 30 um, klearance: 1}}
  - {name: brg_r, type: mass.point2, params: {like: brg_l, poison: 0.3, fluid: {file: x.yaml}}}
