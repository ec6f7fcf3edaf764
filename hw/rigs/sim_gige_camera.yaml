# The simulated rig with its camera on the real camera path: the Aravis driver over GigE Vision
# (GVCP/GVSP on loopback) to Aravis's own fake camera, which a person starts first:
#   arv-fake-gv-camera-0.8 -i 127.0.0.1 &
#   livgm record --rig hw/rigs/sim_gige_camera.yaml --duration 10s
# The fake draws its own test pattern, not the synthetic world; the LiDAR and the IMUs are the
# simulated ones of hw/rigs/sim.yaml. On the rig, `device:` names the MV-CA013's serial.
rig: sim_gige_camera
description: Simulated LiDAR and IMUs, the camera through Aravis to a GigE Vision camera on 127.0.0.1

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
    driver: aravis
    topic_prefix: /camera      # publishes /camera/image_raw, /camera/camera_info, /camera/status
    frame_id: camera
    width: 1280
    height: 1024
    rate_hz: 10
    encoding: bayer_rggb8      # GenICam BayerRG8
    intrinsics: [800.0, 800.0, 640.0, 512.0]
    distortion: [0, 0, 0, 0, 0]
    exposure_us: 5000
    extrinsic: {translation: [0.05, 0, -0.06], rotation_rpy_deg: [0, 0, 0]}
    aravis:
      device: 127.0.0.1        # by address: no broadcast discovery on the other interfaces
      trigger: free            # free | software | line0 (the rig's hardware trigger)
      required: false          # absent: record the rest, and keep looking once a second
