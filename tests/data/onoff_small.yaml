# A signal-only netlist with an `onoff` (test_bounds: its integer parameter `initial`).
netlist: 1
blocks:
  - {name: u, type: constant, params: {value: 1}}
  - {name: f, type: lag, params: {tau: 10 ms}}
  - {name: sw, type: onoff, params: {on: 0.6, off: 0.4}}
signals: [[u.out, f.u], [f.out, sw.u]]
analyses:
  - {name: tr, type: transient, speed: 0 rad/s, t_stop: 0.1 s, outputs: [sw.out]}
