netlist: 1
title: The seed paper's MRD filled with LORD MRX-336AG, fitted by rotordyn fit
# The fluid file examples/fluids/mrx336ag_fitted.yaml was written by
#   rotordyn fit examples/fit/mrx336ag_saturating.yaml
# (saturating law tau_sat tanh(H/h_sat) fitted to the datasheet's tau_y(B) and B(H) curves) and is used
# here unchanged. Run: rotordyn run examples/fit/mrd_with_fitted_fluid.yaml -o out/mrd_fitted
blocks:
  - name: mrd
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: 0.5 A,
             fluid: {file: ../fluids/mrx336ag_fitted.yaml}}
  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
connections:
  - [mrd.journal, ring.p, cage.a]
  - [ground, mrd.housing, cage.b]
analyses:
  - name: current_sweep
    type: mrd
    block: mrd
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: {from: 0 A, to: 3 A, step: 0.1 A}
    distributions: false
    file: current_sweep.csv
