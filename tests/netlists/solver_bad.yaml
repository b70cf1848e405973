# needs: mass.point2
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
environment: {gravity: [0, -9.81 N]}
solver:
  rtol: fast
  atol: {displacement: 1e-9 rad, rotaton: 1e-8}
  linear: dens
  jacobian: numeric
  max_order: 7
  max_step: -1 us
  max_steps: 2.5
  method: bdf
