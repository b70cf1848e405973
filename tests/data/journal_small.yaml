netlist: 1
title: a 400 kg point mass (one journal of an 800 kg rigid rotor) on a plain journal bearing
environment: {gravity: [0, -9.81 m/s^2]}
blocks:
  - {name: rotor, type: mass.point2, params: {mass: 400 kg}}
  - name: brg
    type: bearing.journal
    params: {diameter: 100 mm, length: 50 mm, clearance: 0.1 mm, viscosity: 20 mPa*s}
connections:
  - [rotor.p, brg.journal]
  - [ground, brg.housing]
analyses: []
