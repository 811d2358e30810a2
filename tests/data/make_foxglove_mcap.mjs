// SPDX-License-Identifier: Apache-2.0
// Writes tests/data/foxglove_pose.mcap with Foxglove's own MCAP writer
// (@mcap/core from the npm registry), so that driftlab's reader is tested
// on a file it did not write: the ros1 profile, one topic /pose of ten
// geometry_msgs/PoseStamped, x = 0.1·i m at 1 + 0.1·i s, in chunks of about
// 200 bytes, with a summary. Usage: npm install @mcap/core; node make_foxglove_mcap.mjs OUT
import { McapWriter, TempBuffer } from "@mcap/core";
import { writeFileSync } from "node:fs";

function poseStamped(i) {
  // ROS 1 serialization: Header (seq, stamp sec, nsec, frame_id), Pose (x y z, qx qy qz qw).
  const frame = new TextEncoder().encode("map");
  const bytes = new Uint8Array(4 + 8 + 4 + frame.length + 7 * 8);
  const view = new DataView(bytes.buffer);
  view.setUint32(0, i, true);
  view.setUint32(4, 1 + Math.floor(i / 10), true);
  view.setUint32(8, (i % 10) * 100000000, true);
  view.setUint32(12, frame.length, true);
  bytes.set(frame, 16);
  const pose = [0.1 * i, 0, 0, 0, 0, 0, 1];
  pose.forEach((v, k) => view.setFloat64(16 + frame.length + 8 * k, v, true));
  return bytes;
}

const buffer = new TempBuffer();
const writer = new McapWriter({ writable: buffer, chunkSize: 200 });
await writer.start({ profile: "ros1", library: "@mcap/core" });
const schemaId = await writer.registerSchema({
  name: "geometry_msgs/PoseStamped",
  encoding: "ros1msg",
  data: new TextEncoder().encode("Header header\ngeometry_msgs/Pose pose\n"),
});
const channelId = await writer.registerChannel({ topic: "/pose", schemaId, messageEncoding: "ros1", metadata: new Map() });
for (let i = 0; i < 10; ++i) {
  const t = BigInt(1000000000 + 100000000 * i);
  await writer.addMessage({ channelId, sequence: i, logTime: t, publishTime: t, data: poseStamped(i) });
}
await writer.end();
writeFileSync(process.argv[2], buffer.get());
