#!/usr/bin/env node
// Independent MAVLink check for flight-link, with the npm library node-mavlink (its message
// definitions, CRC_EXTRA values and framing come from mavlink-mappings, generated from the
// official XML; nothing here is shared with the C++ codec).
//
//   node mavlink_crosscheck.cjs <npm-prefix> decode <file>   frames written by flight-link
//   node mavlink_crosscheck.cjs <npm-prefix> encode <file>   frames for flight-link to decode
//
// Both print one line per frame, `frame <msgid> <sysid> <compid> <seq> <payload_len>
// <protocol>`, then `field <xml_name> <value>` per field (arrays comma-separated, floats as the
// exact float32 value), and finally `summary valid=<n> invalid=<n> unknown=<n>` (decode).
'use strict';
const fs = require('node:fs');
const path = require('node:path');

const [prefix, mode, file] = process.argv.slice(2);
if (!prefix || !mode || !file) {
  console.error('usage: mavlink_crosscheck.cjs <npm-prefix> decode|encode <file>');
  process.exit(2);
}
const mav = require(path.join(prefix, 'node_modules', 'node-mavlink'));
const { minimal, common, MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1,
        MavLinkProtocolV2 } = mav;
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

function show(value) {
  if (Array.isArray(value)) return value.map(show).join(',');
  if (typeof value === 'bigint') return value.toString();
  return String(value);
}

function printFields(clazz, data) {
  for (const f of clazz.FIELDS) console.log(`field ${f.source} ${show(data[f.name])}`);
}

if (mode === 'decode') {
  let crcErrors = 0;
  const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors += 1; } });
  const parser = new MavLinkPacketParser();
  let unknown = 0;
  fs.createReadStream(file).pipe(splitter).pipe(parser);
  parser.on('data', (packet) => {
    const h = packet.header;
    const clazz = REGISTRY[h.msgid];
    if (!clazz) { unknown += 1; return; }
    console.log(`frame ${h.msgid} ${h.sysid} ${h.compid} ${h.seq} ${h.payloadLength} ` +
                `${packet.protocol.constructor.NAME}`);
    printFields(clazz, packet.protocol.data(packet.payload, clazz));
  });
  parser.on('end', () => {
    console.log(`summary valid=${splitter.validPackages} invalid=${splitter.invalidPackages + crcErrors} unknown=${unknown}`);
  });
} else if (mode === 'encode') {
  const f32 = Math.fround;
  const msgs = [];
  const hb = new minimal.Heartbeat();
  hb.type = minimal.MavType.QUADROTOR;
  hb.autopilot = minimal.MavAutopilot.PX4;
  hb.baseMode = 0x81;
  hb.customMode = 0x00040000;
  hb.systemStatus = minimal.MavState.ACTIVE;
  hb.mavlinkVersion = 3;
  msgs.push(hb);
  const imu = new common.HighresImu();
  imu.timeUsec = BigInt('123456789012');
  imu.xacc = f32(0.25); imu.yacc = f32(-0.125); imu.zacc = f32(-9.80665);
  imu.xgyro = f32(0.01); imu.ygyro = f32(-0.02); imu.zgyro = f32(0.5);
  imu.xmag = f32(0.2); imu.ymag = f32(0.1); imu.zmag = f32(-0.4);
  imu.absPressure = f32(1013.25); imu.diffPressure = 0; imu.pressureAlt = f32(12.5);
  imu.temperature = f32(31.5); imu.fieldsUpdated = 0x1FFF; imu.id = 1;
  msgs.push(imu);
  const scaled = new common.ScaledImu();
  scaled.timeBootMs = 987654; scaled.xacc = 12; scaled.yacc = -34; scaled.zacc = -1001;
  scaled.xgyro = 5; scaled.ygyro = -6; scaled.zgyro = 700; scaled.xmag = 1; scaled.ymag = 2;
  scaled.zmag = 3; scaled.temperature = 0;  // zero extension: truncated on the wire
  msgs.push(scaled);
  const att = new common.Attitude();
  att.timeBootMs = 123456; att.roll = f32(0.1); att.pitch = f32(-0.2); att.yaw = f32(3.0);
  att.rollspeed = f32(0.01); att.pitchspeed = f32(0.02); att.yawspeed = f32(-0.03);
  msgs.push(att);
  const lp = new common.LocalPositionNed();
  lp.timeBootMs = 123460; lp.x = f32(-1.5); lp.y = f32(2.25); lp.z = f32(-3.125);
  lp.vx = f32(0.1); lp.vy = f32(-0.2); lp.vz = f32(0.3);
  msgs.push(lp);
  const lt = new common.LandingTarget();
  lt.timeUsec = BigInt(5000000); lt.targetNum = 2; lt.frame = common.MavFrame.LOCAL_NED;
  lt.angleX = 0; lt.angleY = 0; lt.distance = f32(4.5); lt.sizeX = 0; lt.sizeY = 0;
  lt.x = f32(-1.0); lt.y = f32(-2.0); lt.z = f32(0.05); lt.q = [1, 0, 0, 0].map(f32);
  lt.type = common.LandingTargetType.VISION_OTHER; lt.positionValid = 1;
  msgs.push(lt);
  const vpe = new common.VisionPositionEstimate();
  vpe.usec = BigInt(5000000); vpe.x = f32(1); vpe.y = f32(2); vpe.z = f32(-3);
  vpe.roll = f32(0.01); vpe.pitch = 0; vpe.yaw = f32(1.5);
  vpe.covariance = Array.from({ length: 21 }, (_, i) => f32(i * 0.01));
  vpe.resetCounter = 4;
  msgs.push(vpe);
  const ts = new common.TimeSync();
  ts.tc1 = BigInt(0); ts.ts1 = BigInt('1700000000123456789'); ts.targetSystem = 1;
  ts.targetComponent = 191;
  msgs.push(ts);

  const v2 = new MavLinkProtocolV2(1, 1);
  const buffers = [];
  msgs.forEach((m, seq) => {
    const buf = v2.serialize(m, seq);
    buffers.push(buf);
    console.log(`frame ${m.constructor.MSG_ID} 1 1 ${seq} ${buf[1]} ${MavLinkProtocolV2.NAME}`);
    printFields(m.constructor, m);
  });
  // One MAVLink 1 heartbeat as well (a v2 receiver must accept v1 frames).
  const v1 = new MavLinkProtocolV1(1, 1);
  const buf1 = v1.serialize(hb, 200);
  buffers.push(buf1);
  console.log(`frame 0 1 1 200 ${buf1[1]} ${MavLinkProtocolV1.NAME}`);
  printFields(minimal.Heartbeat, hb);
  fs.writeFileSync(file, Buffer.concat(buffers));
} else {
  console.error(`unknown mode ${mode}`);
  process.exit(2);
}
