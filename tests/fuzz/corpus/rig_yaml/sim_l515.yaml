# The simulated rig: every device of the handheld rig as its simulated twin, walking a circle
# through a furnished 8 x 6 x 3 m room. This is what the README's first command records.
# Keys that are left out take the documented defaults of core/include/livgm/core/rig_description.hpp.
rig: sim_l515
description: Simulated rig with the Avia, its IMU, a Hikrobot-like camera and a RealSense L515

world:
  scene: box_room          # box_room
  trajectory: circle_walk  # circle_walk | still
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

imus:
  # The external IMU of the rig (on CAN on the real rig), simulated.
  - name: imu
    driver: sim
    topic: /imu/data
    frame_id: imu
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

  # The RealSense L515, simulated: depth 1024 x 768 (16UC1, mm) up to 9 m and its 1280 x 720
  # colour camera, both at 30 Hz. Live, each stream's twin serves its frames through a fake V4L2
  # node in the camera's own units (Z16 in 0.25 mm, YUYV), and the l515 driver reads them as it
  # reads /dev/videoN on the rig. (Rendering this rig is slower than real time on 2 cores, since
  # the L515 alone is 51 million rays a second: live, a frame that is more than a period late is
  # not sent, and `sim world` generates every frame, just not in real time.)
  - name: l515_depth
    driver: l515
    topic_prefix: /l515/depth        # /l515/depth/image_raw, /l515/depth/camera_info
    frame_id: l515_depth
    width: 1024
    height: 768
    rate_hz: 30
    encoding: 16UC1
    max_range_m: 9
    intrinsics: [735.0, 735.0, 512.0, 384.0]   # ~70 x 55 deg
    extrinsic: {translation: [0.08, 0.03, -0.08], rotation_rpy_deg: [0, 0, 0]}
    l515:
      simulator: {}
  - name: l515_color
    driver: l515
    topic_prefix: /l515/color        # /l515/color/image_raw, /l515/color/camera_info
    frame_id: l515_color
    width: 1280
    height: 720
    rate_hz: 30
    encoding: rgb8
    shutter: rolling
    line_time_us: 20
    intrinsics: [900.0, 900.0, 640.0, 360.0]   # ~70 x 43 deg
    extrinsic: {translation: [0.08, 0.045, -0.08], rotation_rpy_deg: [0, 0, 0]}
    l515:
      simulator: {}
