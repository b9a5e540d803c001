scenario: 1
name: minimal
duration: 20
epochs: { rate_hz: 2 }
trajectory:
  step: 0.05
  start: { latitude_deg: 45, longitude_deg: 5, height: 100, heading_deg: 30, speed: 50, roll_deg: 0 }
  segments:
    - { type: constant_velocity, duration: 10 }
    - { type: turn, duration: 10, heading_change_deg: 45, ramp: 2, bank: none }
imu:
  rate_hz: 50
  kind: increments
  errors: { accelerometer_bias: [1e-2, 2e-2, 3e-2], gyro_bias: 1e-5, accelerometer_noise: 1e-3 }
gnss:
  start_time: { week: 2046, seconds_of_week: 388800 }
  constellation: nominal
  pseudorange_sigma: 3
  receiver_clock: &clock { initial_bias: 1, bias_psd: 0.01 }
  ionosphere: true
  initial_ins_error: { position: [1, 2, 3], velocity: 0.1, attitude_deg: 0.05 }
