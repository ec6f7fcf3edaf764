# The simulated rig: every device of the handheld rig as its simulated twin, walking a circle
# through a furnished 8 x 6 x 3 m room. This is what the README's first command records.
# Keys that are left out take the documented defaults of core/include/livgm/core/rig_description.hpp.
rig: sim
description: Simulated handheld rig (Avia-like LiDAR, its IMU, a Hikrobot-like camera)

world:
  scene: box_room          # box_room
  trajectory: circle_walk  # circle_walk | still
  speed_mps: 1.0
  seed: 1

lidars:
  - name: avia
    driver: sim
    topic_prefix: /livox       # publishes /livox/lidar
    frame_id: livox_frame
    points_per_second: 240000  # the Avia's single-return rate
    scan_period_ms: 100
    range_noise_m: 0.02
    max_range_m: 190
    extrinsic: {translation: [0, 0, 0], rotation_rpy_deg: [0, 0, 0]}

imus:
  - name: avia_imu
    driver: sim
    topic: /livox/imu
    frame_id: livox_imu
    rate_hz: 200
    gyro_noise_density: 0.00016   # rad/s/sqrt(Hz), BMI088-like
    accel_noise_density: 0.0016   # m/s^2/sqrt(Hz)
    extrinsic: {translation: [0.011, 0.0234, -0.044], rotation_rpy_deg: [0, 0, 0]}

cameras:
  - name: camera
    driver: sim
    topic_prefix: /camera      # publishes /camera/image_raw and /camera/camera_info
    frame_id: camera
    width: 640
    height: 512
    rate_hz: 10
    encoding: bayer_rggb8
    intrinsics: [400.0, 400.0, 320.0, 256.0]   # fx fy cx cy (pixels): ~77 x 65 deg
    distortion: [0, 0, 0, 0, 0]                # plumb_bob k1 k2 p1 p2 k3
    exposure_us: 5000
    extrinsic: {translation: [0.05, 0, -0.06], rotation_rpy_deg: [0, 0, 0]}
