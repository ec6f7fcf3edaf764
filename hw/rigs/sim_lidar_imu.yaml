# A simulated rig with only the Avia and its built-in IMU: what the LIO needs, and fast to
# generate (no camera to render). The mapping tests use it with livgm sim world.
rig: sim_lidar_imu
description: Simulated Avia-like LiDAR with its built-in IMU

world:
  scene: room
  trajectory: handheld_walk
  speed_mps: 1.0
  seed: 1

lidars:
  # The livox driver talks Livox SDK 1 over real UDP on loopback to a simulated Avia that the
  # recorder starts in-process: the same code path as the real device.
  - name: avia
    driver: livox
    topic_prefix: /livox       # publishes /livox/lidar, /livox/imu and /livox/status
    frame_id: livox_frame
    broadcast_code: "SIMAVIA00000001"
    discovery_port: 55000
    return_mode: single        # single | strongest | dual | triple
    imu: true                  # the Avia's built-in BMI088 at 200 Hz on /livox/imu
    imu_frame_id: livox_imu
    scan_period_ms: 100
    range_noise_m: 0.02
    extrinsic: {translation: [0, 0, 0], rotation_rpy_deg: [0, 0, 0]}
    simulator:
      ip: 127.0.0.2            # the simulated device binds 127.0.0.2:65000
      init_seconds: 1
      time_sync: none          # none | ptp | gps | pps
      # Its IMU's offsets at power-on, in its frame (a real BMI088: typically within ±1 °/s and
      # ±20 mg), added to every sample, in `sim world` and from the simulated Avia alike; none by
      # default. bench/lio_imu_bias.sh maps with them.
      # imu_gyro_bias_deg_s: [0.6, -0.8, 1.0]
      # imu_accel_bias_mg: [-14, 18, 12]

