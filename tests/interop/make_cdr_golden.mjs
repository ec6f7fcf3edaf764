// Encodes the golden messages of tests/unit/recorder/cdr_golden_test.cpp with the reference
// CDR serializer (@foxglove/rosmsg2-serialization) and the standard ROS 2 Humble definitions
// (@foxglove/rosmsg-msgs-common), independent of our own schema text.
//   node make_cdr_golden.mjs OUTDIR   writes OUTDIR/<name>.hex
//   node make_cdr_golden.mjs --check DIR   exits 1 unless DIR's files equal the oracle's output
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { requireTool } from "./npm_tools.mjs";

const { ros2humble } = requireTool("@foxglove/rosmsg-msgs-common");
const { MessageWriter } = requireTool("@foxglove/rosmsg2-serialization");
const { parse } = requireTool("@foxglove/rosmsg");

// Our own types: the .msg file of the recorder, with the standard Header definitions appended.
// `nested`: [type name, file] of our own types the file uses.
const ownType = (file, nested = []) => {
  const read = (f) => readFileSync(new URL(`../../recorder/msg/${f}`, import.meta.url), "utf8");
  const text = read(file) + nested.map(([name, f]) => "\n" + "=".repeat(80) + `\nMSG: ${name}\n` + read(f)).join("") +
    "\n" + "=".repeat(80) + "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
    "=".repeat(80) + "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  return parse(text, { ros2: true });
};

const definitionsOf = (root) => {
  const out = [];
  const visit = (name) => {
    if (out.some((d) => d.name === name)) return;
    const def = ros2humble[name];
    out.push(def);
    for (const f of def.definitions) if (f.isComplex) visit(f.type);
  };
  visit(root);
  return out;
};
const header = { stamp: { sec: 1700000000, nanosec: 123456789 }, frame_id: "" };
const diag = (v) => [v, 0, 0, 0, v, 0, 0, 0, v];
const f32 = (...values) => Array.from(new Uint8Array(new Float32Array(values).buffer));
const u32 = (v) => Array.from(new Uint8Array(new Uint32Array([v]).buffer));
const point = (x, y, z, intensity, tag, line, t) => [...f32(x, y, z, intensity), tag, line, ...u32(t)];
const field = (name, offset, datatype) => ({ name, offset, datatype, count: 1 });

const golden = {
  scan_info: [ownType("ScanInfo.msg"), {
    header: { ...header, frame_id: "livox_frame" }, points: 23998, packets: 250, lost_packets: 2,
  }],
  lidar_status: [ownType("LidarStatus.msg"), {
    header: { ...header, frame_id: "livox_frame" },
    device: "3JEDJ0000000001", connected: true, work_state: 1, init_progress: 0,
    status_word: 0x8200, temperature: 1, voltage: 0, motor: 2, dirty: 1,
    firmware_error: false, pps_ok: true, ptp_ok: false, fan_warning: true, self_heating: false, end_of_life: false,
    time_sync_source: 2, system_status: 1, timestamp_type: 3, last_device_time_ns: -5n,
    packets: 25000n, points: 2400000n, lost_packets: 3n, stranger_datagrams: 4n, malformed_datagrams: 5n,
    reconnects: 1n,
  }],
  camera_status: [ownType("CameraStatus.msg"), {
    header: { ...header, frame_id: "camera" },
    device: "Hikrobot MV-CA013-21UC 00K12345678", connected: true, trigger_mode: "line0",
    frames: 3000n, completed: 3002n, failures: 2n, underruns: 1n, missing_frames: 4n, timeouts: 1n,
    missing_packet_frames: 1n, aborted: 0n, size_mismatches: 0n, malformed: 0n,
    missing_packets: 17n, resent_packets: 16n, reconnects: 1n,
    last_frame_id: 2999, last_device_time_ns: 123456789012n, last_receive_time_ns: 1700000000123456789n,
    clock_offset_ns: -42n, temperature_c: 41.5, last_error: "", resend_requests: 18n,
  }],
  frame_info: [ownType("FrameInfo.msg"), {
    header: { ...header, frame_id: "camera" },
    frame_id: 65001, device_time_ns: 123456789012n, first_packet_time_ns: 1700000000131456789n,
    clock_offset_ns: 1699999876543210987n, trigger_matched: true, trigger_sequence: 4242,
  }],
  trigger_event: [ownType("TriggerEvent.msg"), {
    header: { ...header, frame_id: "camera_trigger" },
    line: "camera_trigger", edge: 1, sequence: 77, raw_time_ns: 1700000000100000000n, generated: true,
  }],
  sync_status: [ownType("SyncStatus.msg", [["livgm_msgs/ClockState", "ClockState.msg"]]), {
    header: { ...header, frame_id: "sync" },
    clocks: [
      { name: "lidar/avia", valid: true, offset_ns: 1699999990123456789n, reference_device_ns: 9876543210n,
        drift_ppm: 49.75, uncertainty_ns: 812.5, pairs: 250000n, outliers: 1n, resets: 0n },
      { name: "gpio/gpiochip0", valid: false, offset_ns: 0n, reference_device_ns: 0n,
        drift_ppm: 0, uncertainty_ns: -1, pairs: 0n, outliers: 0n, resets: 2n },
    ],
    realtime_priority: true, trigger_edges: 36000n, pps_edges: 1200n, nmea_sentences: 1199n, missed_edges: 3n,
    last_lateness_ns: 41000n, max_lateness_ns: -7n, captured_edges: 35999n, frames_matched: 35990n,
    frames_unmatched: 9n, ptp_enabled: true, ptp_reachable: true, ptp_port_state: "MASTER",
    ptp_master_present: true, ptp_offset_ns: -250n, ptp_path_delay_ns: 2880n, last_error: "",
  }],
  imu_status: [ownType("ImuStatus.msg"), {
    header: { ...header, frame_id: "imu" },
    device: "can0 mm7.10", connected: true, bus_state: "error-passive",
    samples: 6000n, frames: 18003n, incomplete_samples: 2n, wrong_length_frames: 1n, unknown_frames: 3n,
    zero_samples: 4n, flagged_samples: 5n, error_frames: 6n, bus_offs: 1n, restarts: 1n, overflows: 7n,
    lost_links: 2n, last_status_bits: 4, temperature_c: 36.5, last_receive_time_ns: 1700000000123456789n,
    last_error: "can0: bus-off",
  }],
  imu: ["sensor_msgs/Imu", {
    header: { ...header, frame_id: "livox_imu" },
    orientation: { x: 0, y: 0, z: 0, w: 1 },
    orientation_covariance: [-1, 0, 0, 0, 0, 0, 0, 0, 0],
    angular_velocity: { x: 0.1, y: -0.2, z: 0.3 },
    angular_velocity_covariance: diag(0.01),
    linear_acceleration: { x: 1, y: 2, z: 9.81 },
    linear_acceleration_covariance: diag(0.02),
  }],
  point_cloud2: ["sensor_msgs/PointCloud2", {
    header: { ...header, frame_id: "livox_frame" },
    height: 1, width: 2,
    fields: [field("x", 0, 7), field("y", 4, 7), field("z", 8, 7), field("intensity", 12, 7),
             field("tag", 16, 2), field("line", 17, 2), field("t", 18, 6)],
    is_bigendian: false, point_step: 22, row_step: 44,
    data: new Uint8Array([...point(1.5, -2.25, 0.5, 100, 0, 3, 0), ...point(10, 20, -3, 7, 16, 5, 4167)]),
    is_dense: true,
  }],
  image: ["sensor_msgs/Image", {
    header: { ...header, frame_id: "camera" },
    height: 2, width: 4, encoding: "bayer_rggb8", is_bigendian: 0, step: 4,
    data: new Uint8Array([0, 1, 2, 3, 4, 5, 6, 7]),
  }],
  compressed_image: ["sensor_msgs/CompressedImage", {
    header: { ...header, frame_id: "camera" }, format: "jpeg", data: new Uint8Array([1, 2, 3]),
  }],
  camera_info: ["sensor_msgs/CameraInfo", {
    header: { ...header, frame_id: "camera" },
    height: 512, width: 640, distortion_model: "plumb_bob",
    d: [0.1, -0.05, 0.001, 0.002, 0],
    k: [400, 0, 320, 0, 400, 256, 0, 0, 1],
    r: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    p: [400, 0, 320, 0, 0, 400, 256, 0, 0, 0, 1, 0],
    binning_x: 0, binning_y: 0,
    roi: { x_offset: 0, y_offset: 0, height: 0, width: 0, do_rectify: false },
  }],
};

const args = process.argv.slice(2);
const check = args[0] === "--check";
const dir = check ? args[1] : args[0];
mkdirSync(dir, { recursive: true });
let mismatches = 0;
for (const [name, [type, message]] of Object.entries(golden)) {
  const definitions = typeof type === "string" ? definitionsOf(type) : type;
  const bytes = new MessageWriter(definitions).writeMessage(message);
  const hex = Buffer.from(bytes).toString("hex") + "\n";
  const path = `${dir}/${name}.hex`;
  if (check) {
    if (readFileSync(path, "utf8") !== hex) {
      console.error(`FAIL: ${path} differs from the reference serializer's output`);
      mismatches++;
    }
  } else {
    writeFileSync(path, hex);
  }
}
if (check && !mismatches) console.log(`golden CDR files in ${dir} match the reference serializer`);
process.exit(mismatches ? 1 : 0);
