netlist: 1
title: MR squeeze-film damper characterisation (Wang et al. 2019, Sec. 3.1, Figs. 5-11)
# The Sec. 3.1 damper: L = 50 mm, R = 75 mm, c = 1 mm, N = 100, eta = 0.3 Pa*s,
# alpha_eta = 500, SG-MRF2035 (variant R, clip on: physics-spec §2.9), on a
# circular centred orbit e_B = 0.6 mm (eccentricity ratio 0.6) at 350 rad/s.
# The `mrd` analyses integrate nothing; the ring mass and squirrel cage only
# make the netlist a valid model (the outer ring of physics-spec §5).
# Run:  rotordyn run examples/paper/mrd_characterisation.yaml -o out/mrd
# Numbers against the paper: docs/mrd-model.md §6.
parameters:
  I: 0.5 A
blocks:
  - name: mrd
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, viscosity: 0.3 Pa*s,
             core_viscosity_ratio: 500, coil_turns: 100, current: $I,
             fluid: {file: ../fluids/sg_mrf2035.yaml}}
  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
connections:
  - [mrd.journal, ring.p, cage.a]
  - [ground, mrd.housing, cage.b]
analyses:
  # Figs. 7 and 11: p_max, tau_y_max, K_eq, C_eq against the current at eps = 0.6.
  - name: current_sweep
    type: mrd
    block: mrd
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: {from: 0 A, to: 3 A, step: 0.05 A}
    distributions: false
    file: current_sweep.csv
  # Fig. 5: core volume (fraction of the squeeze-half gap) over 0-1.5 A, fine steps.
  - name: core_volume
    type: mrd
    block: mrd
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: {from: 0 A, to: 1.5 A, step: 0.01 A}
    distributions: false
    file: core_volume.csv
  # Figs. 8 and 9: mid-plane pressure and pressure field at 0, 0.5, 2, 3 A.
  - name: pressure
    type: mrd
    block: mrd
    orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s}
    current: [0 A, 0.5 A, 2 A, 3 A]
    file: pressure.csv
  # Fig. 6: yield surfaces at 0.03, 0.5, 1, 1.5 A, at the angle of maximum
  # squeeze velocity (90 deg) and at each row's angle of maximum pressure.
  - name: yield_surfaces
    type: mrd
    block: mrd
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: [0.03 A, 0.5 A, 1 A, 1.5 A]
    angles: [90 deg]
    file: yield_surfaces.csv
  # Fig. 10: K_eq, C_eq against the eccentricity ratio 0.4-0.9 at 0.5 A.
  - name: eccentricity_sweep
    type: mrd
    block: mrd
    orbit: {whirl: 350 rad/s}
    eccentricity_ratio: {from: 0.4, to: 0.9, step: 0.025}
    current: 0.5 A
    distributions: false
    file: eccentricity_sweep.csv
