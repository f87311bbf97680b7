// Independent check of a QGroundControl .plan and a QGC WPL 110 .waypoints written by
// pathcheck: parsed with Node's own JSON and by splitting the text, checked against the
// trajectory CSV of the same flight (the first and last waypoints are its first and last
// positions, converted by an independent flat-earth step of 1e-4 relative accuracy).
// Usage: node check_plan.mjs FILE.plan FILE.waypoints TRAJECTORY.csv LAT LON ALT
import { readFileSync } from "node:fs";

const [plan, wpl, csv, lat0, lon0, alt0] = process.argv.slice(2);
const fail = (message) => {
  console.error(`check_plan: ${message}`);
  process.exit(1);
};
const p = JSON.parse(readFileSync(plan, "utf8"));
if (p.fileType !== "Plan" || p.version !== 1) fail("not a Plan version 1");
const m = p.mission;
if (m.version !== 2 || m.firmwareType !== 12 || m.vehicleType !== 2) fail("mission header");
const home = m.plannedHomePosition;
if (home[0] !== Number(lat0) || home[1] !== Number(lon0) || home[2] !== Number(alt0)) fail("home");
const items = m.items;
if (items[0].command !== 22) fail("the first item is not a takeoff");
if (items[1].command !== 178 || items[1].params[0] !== 1) fail("no ground speed change first");
for (const [i, it] of items.entries()) {
  // Positions relative to home (3); a speed change is a command without one (2: PX4 refuses
  // DO_CHANGE_SPEED in any other frame).
  const frame = it.command === 178 ? 2 : 3;
  if (it.type !== "SimpleItem" || it.doJumpId !== i + 1 || it.frame !== frame) fail(`item ${i + 1}`);
  if (![16, 22, 178].includes(it.command)) fail(`command ${it.command}`);
  if (it.params.length !== 7) fail(`item ${i + 1} params`);
}
const waypoints = items.filter((it) => it.command !== 178);
// The WPL file: the same items after the home row, tab-separated, 12 fields.
const rows = readFileSync(wpl, "utf8").trim().split("\n");
if (rows[0] !== "QGC WPL 110") fail("WPL header");
if (rows.length !== items.length + 2) fail(`WPL has ${rows.length - 2} items, plan ${items.length}`);
for (const [i, row] of rows.slice(2).entries()) {
  const f = row.split("\t").map(Number);
  if (f.length !== 12 || f[0] !== i + 1 || f[2] !== items[i].frame || f[3] !== items[i].command) {
    fail(`WPL row ${i + 1}`);
  }
  for (const k of [4, 5, 6]) {
    const q = items[i].params[k];
    if (Math.abs(f[k + 4] - q) > 1e-12 * Math.max(1, Math.abs(q))) fail(`WPL row ${i + 1} param`);
  }
}
// Against the trajectory: first and last positions.
const lines = readFileSync(csv, "utf8").trim().split("\n");
const header = lines[0].split(",");
const at = (line, name) => Number(line.split(",")[header.indexOf(name)]);
const R = 6371000.0;
for (const [line, it] of [[lines[1], waypoints[0]], [lines[lines.length - 1], waypoints.at(-1)]]) {
  const north = (it.params[4] - lat0) * (Math.PI / 180) * R;
  const east = (it.params[5] - lon0) * (Math.PI / 180) * R * Math.cos((lat0 * Math.PI) / 180);
  const tol = 2e-3 * Math.max(10, Math.hypot(north, east)) + 0.01;
  if (Math.abs(north - at(line, "x_m")) > tol || Math.abs(east - at(line, "y_m")) > tol)
    fail(`waypoint at ${north}, ${east} vs the trajectory's ${at(line, "x_m")}, ${at(line, "y_m")}`);
  if (Math.abs(it.params[6] + at(line, "z_m")) > 0.01) fail("height");
}
console.log(`check_plan: ${items.length} items, ${waypoints.length} waypoints: ok`);
