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
  still_s: 1               # once every device streams, the rig stands still this long, then walks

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
      imu_noise: bmi088        # bmi088 (the data sheet's noise, as sim world writes it) | none (exact)
      # Its IMU's offsets at power-on, in its frame (a real BMI088: typically within ±1 °/s and
      # ±20 mg), added to every sample, in `sim world` and from the simulated Avia alike; none by
      # default. bench/lio_imu_bias.sh maps with them.
      # imu_gyro_bias_deg_s: [0.6, -0.8, 1.0]
      # imu_accel_bias_mg: [-14, 18, 12]

imus:
  # The external IMU of the rig, a Bosch MM7.10 on CAN, through the real canimu driver: its
  # simulated twin sends the MM7.10's three frames per sample on a fake CAN bus (this machine's
  # kernel has no SocketCAN), which the driver reads as it reads can0 on the rig.
  - name: imu
    driver: canimu
    topic: /imu/data             # and /imu/status
    frame_id: imu
    rate_hz: 200
    gyro_noise_density: 0.00016   # rad/s/sqrt(Hz)
    accel_noise_density: 0.0016   # m/s^2/sqrt(Hz)
    extrinsic: {translation: [0.011, 0.0234, -0.044], rotation_rpy_deg: [0, 0, 0]}
    can:
      interface: can0
      bitrate: 1000000
      protocol: mm7.10           # mm7.10 | mm5.10
      ids: [0x174, 0x178, 0x17C]  # the sensor's three frames, in order
      gyro_axes: [-roll, pitch, yaw]  # x, y, z of frame_id (the Bosch ROS driver negates roll)
      accel_axes: [ax, ay, az]
      # The real sensor sends on its own clock (3 periods, the default, suits it); the simulated
      # one shares this machine's cores with the renderer and can stall for a few periods.
      lost_after_periods: 20
      simulator: {}

cameras:
  # The camera on the real camera path: the Aravis driver over GigE Vision (GVCP/GVSP on
  # loopback) to a simulated MV-CA013 that the recorder starts in-process, built on Aravis's
  # fake camera and rendering the world at each frame's stamp. For the in-process camera
  # without the protocol, set `driver: sim` and drop the `aravis:` block.
  - name: camera
    driver: aravis
    topic_prefix: /camera      # publishes /camera/image_raw, /camera/camera_info, /camera/status
    frame_id: camera
    width: 640
    height: 512
    rate_hz: 10
    encoding: bayer_rggb8      # GenICam BayerRG8
    intrinsics: [400.0, 400.0, 320.0, 256.0]   # fx fy cx cy (pixels): ~77 x 65 deg
    distortion: [0, 0, 0, 0, 0]                # plumb_bob k1 k2 p1 p2 k3
    exposure_us: 5000
    extrinsic: {translation: [0.05, 0, -0.06], rotation_rpy_deg: [0, 0, 0]}
    aravis:
      # line0: the rig's hardware trigger. The simulated trigger line fires on the rig clock's
      # 100 ms grid (.000, .100, ...), so frames line up with the LiDAR's scans; free | software
      # also work.
      trigger: line0
      # Aravis's fake camera serves only an address an interface holds: 127.0.0.1 here, so
      # arv-fake-gv-camera-0.8 cannot run beside this rig.
      simulator: {ip: 127.0.0.1, serial: SIMCA013}

sync:
  # The sync service, in-process (livgm record) or on its own (livgm syncd). This rig has no GPIO,
  # so its lines are on a fake chip that exists only in this process; on the rig, name the chip
  # (gpio_chip: /dev/gpiochip0) and the header's line offsets.
  gpio_chip: fake
  camera_trigger: {line: 17, rate_hz: 10, width_us: 1000}   # edges at .000, .100, ... of rig time
  pps: {line: 18, width_ms: 100}                            # for the Avia's sync input
  capture:
    # The camera's exposure-active output, jumpered back to an input in the fake chip.
    - {name: exposure, line: 22, edges: rising, fake_source: 17}
