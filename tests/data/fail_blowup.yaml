netlist: 1
title: A circulatory (follower-force) instability that overflows in about 1 ms (failure test)
# kxy = -kyx = 1e12 N/m on 1 kg: eigenvalues lambda^2 = -(kxx +- i kxy)/m, growth rate
# ~ sqrt(kxy/(2m)) = 7e5 1/s, so x reaches 1e308 m and the residual turns non-finite near
# t = 1 ms; IDA gives up with IDA_REP_RES_ERR. Gravity starts the motion from rest.
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m, kxy: 1e12 N/m,
                                             kyx: -1e12 N/m}}
connections:
  - [m.p, k.a]
  - [ground, k.b]
environment: {gravity: [0, -9.81 m/s^2]}
analyses:
  - {name: blowup, type: transient, speed: 100 rad/s, t_stop: 10 ms, dt_out: 0.1 ms,
     outputs: [m.x], file: blowup.csv}
