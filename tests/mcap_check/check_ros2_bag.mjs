#!/usr/bin/env node
// Independent check of a ROS 2 bag written by pathcheck --trajectory FILE.mcap. The bag is read
// with the official MCAP reader (@mcap/core); each channel's ros2msg schema is parsed by
// @foxglove/rosmsg and its CDR messages decoded by @foxglove/rosmsg2-serialization (Foxglove's,
// sharing no code with qpath). Every message type is compared field by field with the trajectory
// CSV of the same flight: REP 103 frames (map ENU, base_link FLU) for the ROS messages, NED for
// PX4's setpoint.
// Usage: node check_ros2_bag.mjs BAG.mcap TRAJECTORY.csv
import { open, readFile } from "node:fs/promises";

let McapIndexedReader, FileHandleReadable, loadDecompressHandlers, parse, MessageReader;
try {
  ({ McapIndexedReader } = await import("@mcap/core"));
  ({ FileHandleReadable } = await import("@mcap/nodejs"));
  ({ loadDecompressHandlers } = await import("@mcap/support"));
  ({ parse } = await import("@foxglove/rosmsg"));
  ({ MessageReader } = await import("@foxglove/rosmsg2-serialization"));
} catch (error) {
  console.error(`check_ros2_bag: cannot load the npm packages (${error.message}); ` +
                "run share/setup/install-node-deps.sh");
  process.exit(1);
}

// (--expect-nan: the flight's body x passes near vertical, where PX4's yaw is NaN.)
const [bagPath, csvPath, option] = process.argv.slice(2);
const expectNan = option === "--expect-nan";
let nanSetpoints = 0;
const errors = [];
const fail = (m) => { if (errors.length < 20) errors.push(m); };
const near = (a, b, tol, what) => { if (!(Math.abs(a - b) <= tol)) fail(`${what}: ${a} vs ${b}`); };

// The trajectory CSV, by column name.
const lines = (await readFile(csvPath, "utf8")).trim().split("\n");
const names = lines[0].split(",");
const rows = lines.slice(1).map((l) => {
  const v = l.split(",").map(Number);
  return Object.fromEntries(names.map((n, i) => [n, v[i]]));
});

const handle = await open(bagPath, "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(handle),
  decompressHandlers: await loadDecompressHandlers(),
});
if (reader.header.profile !== "ros2") fail(`profile '${reader.header.profile}'`);
const decoders = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (schema.encoding !== "ros2msg" || channel.messageEncoding !== "cdr") fail(`${channel.topic} encodings`);
  // The ros2 profile requires the offered QoS as rosbag2 writes it (YAML, a list of profiles).
  const qos = channel.metadata.get("offered_qos_profiles");
  // Sent once (the whole path, the whole trajectory): latched, transient local; else volatile.
  const latched = channel.topic === "/qpath/path" || channel.topic === "/qpath/trajectory";
  const durability = latched ? /\n  depth: 1\n  reliability: 1\n  durability: 1\n/
                             : /\n  depth: 10\n  reliability: 1\n  durability: 2\n/;
  if (!qos || !qos.startsWith("- history: ") || !durability.test(qos)) {
    fail(`${channel.topic}: offered_qos_profiles '${qos}'`);
  }
  const definition = parse(new TextDecoder().decode(schema.data), { ros2: true });
  decoders.set(id, { topic: channel.topic, type: schema.name, reader: new MessageReader(definition) });
}
const byTopic = {};
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const d = decoders.get(m.channelId);
  (byTopic[d.topic] ??= []).push({ t: m.logTime, msg: d.reader.readMessage(m.data) });
}
await handle.close();

const expectTypes = {
  "/qpath/path": "nav_msgs/msg/Path",
  "/qpath/trajectory": "trajectory_msgs/msg/MultiDOFJointTrajectory",
  "/qpath/pose": "geometry_msgs/msg/PoseStamped",
  "/tf": "tf2_msgs/msg/TFMessage",
  "/fmu/in/trajectory_setpoint": "px4_msgs/msg/TrajectorySetpoint",
};
for (const [topic, type] of Object.entries(expectTypes)) {
  const d = [...decoders.values()].find((x) => x.topic === topic);
  if (!d || d.type !== type) fail(`${topic}: expected ${type}`);
}
const n = rows.length;
for (const [topic, count] of [["/qpath/pose", n], ["/tf", n], ["/fmu/in/trajectory_setpoint", n],
                              ["/qpath/path", 1], ["/qpath/trajectory", 1]]) {
  if ((byTopic[topic] ?? []).length !== count) fail(`${topic}: ${(byTopic[topic] ?? []).length} messages, expected ${count}`);
}

// The FLU body's axes in ENU from a quaternion {x, y, z, w}.
function rotate(q, v) {
  const { x, y, z, w } = q;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
          v[2] + w * t[2] + (x * t[1] - y * t[0])];
}
// The CSV's FRD attitude in NED, as the same axes in ENU: x_FLU = x_FRD, z_FLU = -z_FRD.
function csvAxes(r) {
  const q = { w: r.qw, x: r.qx, y: r.qy, z: r.qz };
  const toEnu = (v) => [v[1], v[0], -v[2]];
  const x = toEnu(rotate(q, [1, 0, 0])), z = toEnu(rotate(q, [0, 0, 1]));
  return { x, z: z.map((c) => -c) };
}
function checkPose(p, r, what) {
  near(p.position.x, r.y_m, 1e-9, `${what} east`);
  near(p.position.y, r.x_m, 1e-9, `${what} north`);
  near(p.position.z, -r.z_m, 1e-9, `${what} up`);
  const want = csvAxes(r);
  const x = rotate(p.orientation, [1, 0, 0]), z = rotate(p.orientation, [0, 0, 1]);
  for (let k = 0; k < 3; k++) {
    near(x[k], want.x[k], 1e-9, `${what} body x`);
    near(z[k], want.z[k], 1e-9, `${what} body z`);
  }
}
const stampOf = (s) => s.sec + s.nanosec * 1e-9;

(byTopic["/qpath/pose"] ?? []).forEach(({ t, msg }, i) => {
  const r = rows[i];
  near(Number(t) * 1e-9, r.t_s, 1e-9, `pose ${i} log time`);
  near(stampOf(msg.header.stamp), r.t_s, 1e-9, `pose ${i} stamp`);
  if (msg.header.frame_id !== "map") fail(`pose frame ${msg.header.frame_id}`);
  checkPose(msg.pose, r, `pose ${i}`);
});
(byTopic["/tf"] ?? []).forEach(({ msg }, i) => {
  const tr = msg.transforms[0];
  if (msg.transforms.length !== 1 || tr.child_frame_id !== "base_link") fail(`tf ${i} frames`);
  checkPose({ position: tr.transform.translation, orientation: tr.transform.rotation }, rows[i], `tf ${i}`);
});
(byTopic["/fmu/in/trajectory_setpoint"] ?? []).forEach(({ msg }, i) => {
  const r = rows[i];
  near(Number(msg.timestamp), Math.round(r.t_s * 1e6), 0, `setpoint ${i} timestamp`);
  const f = (v, names, what) => names.forEach((c, k) => near(v[k], r[c], 1e-5 * Math.max(1, Math.abs(r[c])), `setpoint ${i} ${what}`));
  f(msg.position, ["x_m", "y_m", "z_m"], "position");
  f(msg.velocity, ["vx_mps", "vy_mps", "vz_mps"], "velocity");
  f(msg.acceleration, ["ax_mps2", "ay_mps2", "az_mps2"], "acceleration");
  f(msg.jerk, ["jx_mps3", "jy_mps3", "jz_mps3"], "jerk");
  // Where body x is within 5.7 deg of vertical, PX4's yaw is undefined: NaN, "not controlled".
  const noseUp = Math.abs(2 * (r.qx * r.qz - r.qw * r.qy));
  if (Number.isNaN(msg.yaw) || Number.isNaN(msg.yawspeed)) {
    if (!(Number.isNaN(msg.yaw) && Number.isNaN(msg.yawspeed)) || noseUp < 0.995 - 1e-6) {
      fail(`setpoint ${i}: yaw ${msg.yaw}, yawspeed ${msg.yawspeed} with body x ${noseUp} up`);
    }
    nanSetpoints++;
    return;
  }
  if (noseUp > 0.995 + 1e-6) fail(`setpoint ${i}: a yaw with body x ${noseUp} up`);
  near(msg.yaw, (r.yaw_deg * Math.PI) / 180, 1e-6, `setpoint ${i} yaw`);
});
if (expectNan !== (nanSetpoints > 0)) fail(`${nanSetpoints} setpoints without a yaw`);
// The yaw rate against the yaw's own differences (unwrapped).
const sp = (byTopic["/fmu/in/trajectory_setpoint"] ?? []).map((x) => x.msg);
for (let i = 1; i + 1 < sp.length; i++) {
  if ([sp[i - 1], sp[i], sp[i + 1]].some((x) => Number.isNaN(x.yaw))) continue;
  let d = sp[i + 1].yaw - sp[i - 1].yaw;
  d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
  const dt = rows[i + 1].t_s - rows[i - 1].t_s;
  // (Where the rate itself changes fast, at the turns' ends, the difference averages it.)
  const steep = Math.abs(sp[i + 1].yawspeed - sp[i - 1].yawspeed);
  near(sp[i].yawspeed, d / dt, 0.05 + steep, `setpoint ${i} yawspeed`);
}
const path = byTopic["/qpath/path"]?.[0]?.msg;
if (path) {
  if (path.poses.length !== n) fail(`path has ${path.poses.length} poses`);
  path.poses.forEach((p, i) => checkPose(p.pose, rows[i], `path pose ${i}`));
}
const traj = byTopic["/qpath/trajectory"]?.[0]?.msg;
if (traj) {
  if (traj.joint_names.length !== 1 || traj.joint_names[0] !== "base_link") fail("joint names");
  if (traj.points.length !== n) fail(`trajectory has ${traj.points.length} points`);
  traj.points.forEach((p, i) => {
    const r = rows[i];
    checkPose({ position: p.transforms[0].translation, orientation: p.transforms[0].rotation }, r, `point ${i}`);
    near(p.velocities[0].linear.x, r.vy_mps, 1e-9, `point ${i} velocity east`);
    near(p.velocities[0].linear.z, -r.vz_mps, 1e-9, `point ${i} velocity up`);
    near(p.velocities[0].angular.x, r.p_radps, 1e-9, `point ${i} roll rate`);
    near(p.velocities[0].angular.y, -r.q_radps, 1e-9, `point ${i} pitch rate (FLU)`);
    near(p.accelerations[0].linear.y, r.ax_mps2, 1e-9, `point ${i} acceleration north`);
    near(stampOf(p.time_from_start), r.t_s, 1e-9, `point ${i} time_from_start`);
  });
}
if (errors.length) {
  for (const e of errors) console.error(`check_ros2_bag: ${e}`);
  process.exit(1);
}
console.log(`check_ros2_bag: ${n} samples, 5 message types decoded and equal to the CSV: ok`);
