#!/bin/sh
# Makes the ANFIS example data from a closed form (no measured data): a pendulum-like joint
#   theta(t) = 1.0 sin(2 pi t) + 0.3 sin(6 pi t + 1)                     [rad]
#   omega, alpha = its first and second time derivatives (analytic)       [rad/s, rad/s^2]
#   torque = 0.3 alpha + 2.943 sin(theta) + 0.5 omega                     [N m]
#   (I = 0.3 kg m^2, m g l = 1.2 * 9.81 * 0.25 N m, viscous damping 0.5 N m s/rad)
# pendulum_train.csv: t = 0, 0.005, ..., 0.995 s; pendulum_check.csv: the same grid shifted
# by 0.0025 s (an interleaved band, as the paper trains on one band and checks on another).
# Run from this folder: sh make_pendulum.sh
gen() {
  awk -v OFF="$1" 'BEGIN {
    pi = atan2(0, -1); w1 = 2 * pi; w3 = 6 * pi
    print "time,angle,velocity,acceleration,torque"
    for (i = 0; i < 200; i++) {
      t = i * 0.005 + OFF
      th = 1.0 * sin(w1 * t) + 0.3 * sin(w3 * t + 1)
      om = 1.0 * w1 * cos(w1 * t) + 0.3 * w3 * cos(w3 * t + 1)
      al = -1.0 * w1 * w1 * sin(w1 * t) - 0.3 * w3 * w3 * sin(w3 * t + 1)
      tq = 0.3 * al + 2.943 * sin(th) + 0.5 * om
      printf "%.4f,%.6f,%.6f,%.6f,%.6f\n", t, th, om, al, tq
    }
  }'
}
gen 0 > pendulum_train.csv
gen 0.0025 > pendulum_check.csv
