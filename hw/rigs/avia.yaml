# The handheld rig with a real Livox Avia on its Ethernet port.
#
# Avia factory addressing: the device has a static IP 192.168.1.1XX (XX = the last two digits
# of its serial number) and talks to a host in 192.168.1.0/24. Give the rig's Ethernet port
# an address there, e.g. 192.168.1.50/24 (see hw/ for the wiring and network set-up).
#
# PLACEHOLDERS: the extrinsics below are NOT calibrated values. They are the nominal mounting
# of the rig drawing and must be replaced by a calibration before mapping results are trusted.
rig: avia
description: Handheld rig, Livox Avia over Ethernet (Livox SDK 1)

lidars:
  - name: avia
    driver: livox
    topic_prefix: /livox              # /livox/lidar, /livox/imu, /livox/status
    frame_id: livox_frame
    # The 15-character code on the device's label (serial number + one digit). Left empty,
    # the driver connects to the first Avia it hears and says so in the log.
    broadcast_code: ""
    host_ip: ""                       # empty: the local address in the Avia's subnet
    discovery_port: 55000             # the Livox SDK 1 discovery port
    return_mode: single               # single | strongest | dual | triple
    imu: true                         # the built-in BMI088 at 200 Hz on /livox/imu
    imu_frame_id: livox_imu
    scan_period_ms: 100
    # PLACEHOLDER: body <- LiDAR, nominal mounting, not calibrated.
    extrinsic: {translation: [0.0, 0.0, 0.0], rotation_rpy_deg: [0.0, 0.0, 0.0]}

imus:
  # The rig's external IMU, a Bosch MM7.10 on the CAN bus (SocketCAN can0, 1 Mbit/s; the bitrate
  # is set where the interface is brought up, by systemd-networkd's [CAN] BitRate=).
  # PLACEHOLDERS: the IDs, rate and scaling are the MM7.10 defaults of the Bosch documentation
  # (shared notes §4); IDs, bitrate and rate are per-order settings of each unit, so check its
  # calibration sheet. The noise densities and the extrinsic are nominal, not measured.
  - name: imu
    driver: canimu
    topic: /imu/data                  # and /imu/status
    frame_id: imu
    rate_hz: 100
    gyro_noise_density: 0.00016       # PLACEHOLDER, rad/s/sqrt(Hz)
    accel_noise_density: 0.0016       # PLACEHOLDER, m/s^2/sqrt(Hz)
    extrinsic: {translation: [0.0, 0.0, 0.0], rotation_rpy_deg: [0.0, 0.0, 0.0]}  # PLACEHOLDER
    can:
      interface: can0
      bitrate: 1000000
      protocol: mm7.10                # mm7.10 | mm5.10
      ids: [0x174, 0x178, 0x17C]      # yaw rate + ay, roll rate + ax, pitch rate + az
      gyro_axes: [-roll, pitch, yaw]  # x, y, z of frame_id; the Bosch ROS driver negates roll
      accel_axes: [ax, ay, az]
      lost_after_periods: 3

cameras:
  # The Hikrobot MV-CA013-21UC on USB3 Vision, exposed by the host's trigger line on its Line0
  # (opto-isolated input, 6-pin connector pin 2, OPTO_GND pin 5: hw/wiring.md).
  # PLACEHOLDERS: intrinsics, distortion and extrinsic are nominal, not calibrated.
  - name: camera
    driver: aravis
    topic_prefix: /camera
    frame_id: camera
    width: 1280
    height: 1024
    rate_hz: 10
    encoding: bayer_rggb8
    intrinsics: [863.0, 863.0, 640.0, 512.0]  # PLACEHOLDER
    distortion: [0, 0, 0, 0, 0]               # PLACEHOLDER
    exposure_us: 5000
    extrinsic: {translation: [0.05, 0.0, -0.06], rotation_rpy_deg: [0.0, 0.0, 0.0]}  # PLACEHOLDER
    aravis:
      trigger: line0
      device: ""            # empty: the first camera found (the log says which); or its serial

sync:
  # The host is the sync board (hw/wiring.md). PLACEHOLDERS: the chip and line offsets of the
  # board's 40-pin header that the trigger, PPS and exposure wires are on (`gpioinfo`).
  gpio_chip: /dev/gpiochip0
  camera_trigger: {line: 17, rate_hz: 10, width_us: 1000}  # to the camera's Line0
  pps: {line: 18, width_ms: 100}                           # to the Avia's sync input, via RS485
  gprmc: {port: /dev/livgm-gprmc, baud: 9600, delay_ms: 50}  # the UTC of each PPS (udev names the port)
  capture:
    - {name: exposure, line: 22, edges: rising}            # the camera's Line1 (exposure active)
  ptp: {uds_address: /var/run/ptp4l}                      # ptp4l@lidar0, master on the LiDAR port
