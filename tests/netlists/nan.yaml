# needs: mass.point2
# apply: local
netlist: 1
blocks:
  - {name: a, type: mass.point2, params: {clearance: .nan, k: nan N/m}}
  - {name: b, type: mass.point2, params: {clearance: inf m, k: .inf}}
  - {name: c, type: mass.point2, params: {clearance: "", k: 3 N/m junk}}
  - {name: d, type: mass.point2, params: {clearance: 0x10, k: 1e308 GN/m}}
