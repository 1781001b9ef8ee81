// flight-link's frames against node-mavlink (npm): every frame flight-link sends is decoded by
// node-mavlink field for field, and frames node-mavlink encodes are decoded by flight-link field
// for field. The expected values on each side are the other side's, never the codec's own output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mmeloc/flight_link/link.hpp"
#include "mmeloc/flight_link/messages.hpp"

namespace fl = mmeloc::flight_link;
using Bytes = std::vector<std::uint8_t>;

namespace {

struct NodeFrame {
  std::uint32_t msgid = 0;
  int sysid = 0, compid = 0, seq = 0, payload_len = 0;
  std::string protocol;
  std::map<std::string, std::string> fields;
};

struct NodeOutput {
  std::vector<NodeFrame> frames;
  std::string summary;
};

std::filesystem::path temp_file(const std::string& stem) {
  return std::filesystem::temp_directory_path() /
         (stem + "_" + std::to_string(::getpid()) + ".bin");
}

// Runs the cross-check script; fails the test if node is missing or the script fails.
NodeOutput run_node(const std::string& mode, const std::filesystem::path& file) {
  NodeOutput out;
  const std::string node = MMELOC_NODE_EXECUTABLE;
  if (node.empty() || node.find("NOTFOUND") != std::string::npos) {
    ADD_FAILURE() << "node (Node.js) not found at configure time: install the Debian packages "
                     "nodejs and npm for the MAVLink cross-check";
    return out;
  }
  const std::string cmd = node + " " + MMELOC_CROSSCHECK_SCRIPT + " " + MMELOC_NPM_PREFIX + " " +
                          mode + " " + file.string() + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << cmd;
    return out;
  }
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  const int rc = ::pclose(pipe);
  if (rc != 0) {
    ADD_FAILURE() << cmd << " failed (" << rc << "):\n" << text;
    return out;
  }
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (kind == "frame") {
      NodeFrame f;
      ls >> f.msgid >> f.sysid >> f.compid >> f.seq >> f.payload_len >> f.protocol;
      out.frames.push_back(f);
    } else if (kind == "field" && !out.frames.empty()) {
      std::string name, value;
      ls >> name >> value;
      out.frames.back().fields[name] = value;
    } else if (kind == "summary") {
      out.summary = line;
    } else if (!line.empty()) {
      ADD_FAILURE() << "unexpected output line: " << line;
    }
  }
  return out;
}

// Field values of our structs by their XML names, as numbers (integers exactly, floats as the
// float32 value widened to double, which node-mavlink prints exactly).
using Values = std::map<std::string, std::vector<double>>;

Values values(const fl::Heartbeat& m) {
  return {{"custom_mode", {double(m.custom_mode)}},
          {"type", {double(m.type)}},
          {"autopilot", {double(m.autopilot)}},
          {"base_mode", {double(m.base_mode)}},
          {"system_status", {double(m.system_status)}},
          {"mavlink_version", {double(m.mavlink_version)}}};
}
Values values(const fl::HighresImu& m) {
  return {{"time_usec", {double(m.time_usec)}},
          {"xacc", {m.xacc}},
          {"yacc", {m.yacc}},
          {"zacc", {m.zacc}},
          {"xgyro", {m.xgyro}},
          {"ygyro", {m.ygyro}},
          {"zgyro", {m.zgyro}},
          {"xmag", {m.xmag}},
          {"ymag", {m.ymag}},
          {"zmag", {m.zmag}},
          {"abs_pressure", {m.abs_pressure}},
          {"diff_pressure", {m.diff_pressure}},
          {"pressure_alt", {m.pressure_alt}},
          {"temperature", {m.temperature}},
          {"fields_updated", {double(m.fields_updated)}},
          {"id", {double(m.id)}}};
}
Values values(const fl::ScaledImu& m) {
  return {{"time_boot_ms", {double(m.time_boot_ms)}},
          {"xacc", {double(m.xacc)}},
          {"yacc", {double(m.yacc)}},
          {"zacc", {double(m.zacc)}},
          {"xgyro", {double(m.xgyro)}},
          {"ygyro", {double(m.ygyro)}},
          {"zgyro", {double(m.zgyro)}},
          {"xmag", {double(m.xmag)}},
          {"ymag", {double(m.ymag)}},
          {"zmag", {double(m.zmag)}},
          {"temperature", {double(m.temperature)}}};
}
Values values(const fl::Attitude& m) {
  return {{"time_boot_ms", {double(m.time_boot_ms)}},
          {"roll", {m.roll}},
          {"pitch", {m.pitch}},
          {"yaw", {m.yaw}},
          {"rollspeed", {m.rollspeed}},
          {"pitchspeed", {m.pitchspeed}},
          {"yawspeed", {m.yawspeed}}};
}
Values values(const fl::LocalPositionNed& m) {
  return {{"time_boot_ms", {double(m.time_boot_ms)}},
          {"x", {m.x}},
          {"y", {m.y}},
          {"z", {m.z}},
          {"vx", {m.vx}},
          {"vy", {m.vy}},
          {"vz", {m.vz}}};
}
Values values(const fl::LandingTarget& m) {
  return {{"time_usec", {double(m.time_usec)}},
          {"angle_x", {m.angle_x}},
          {"angle_y", {m.angle_y}},
          {"distance", {m.distance}},
          {"size_x", {m.size_x}},
          {"size_y", {m.size_y}},
          {"target_num", {double(m.target_num)}},
          {"frame", {double(m.frame)}},
          {"x", {m.x}},
          {"y", {m.y}},
          {"z", {m.z}},
          {"q", {m.q[0], m.q[1], m.q[2], m.q[3]}},
          {"type", {double(m.type)}},
          {"position_valid", {double(m.position_valid)}}};
}
Values values(const fl::VisionPositionEstimate& m) {
  Values v{{"usec", {double(m.usec)}},
           {"x", {m.x}},
           {"y", {m.y}},
           {"z", {m.z}},
           {"roll", {m.roll}},
           {"pitch", {m.pitch}},
           {"yaw", {m.yaw}},
           {"reset_counter", {double(m.reset_counter)}}};
  v["covariance"] = std::vector<double>(m.covariance.begin(), m.covariance.end());
  return v;
}
Values values(const fl::Timesync& m) {
  return {{"tc1", {double(m.tc1)}},
          {"ts1", {double(m.ts1)}},
          {"target_system", {double(m.target_system)}},
          {"target_component", {double(m.target_component)}}};
}

std::vector<double> parse_numbers(const std::string& s) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::strtod(item.c_str(), nullptr));
  return out;
}

// Every field node-mavlink reports equals ours, and it reports every field we have.
void expect_same_fields(const NodeFrame& f, const Values& ours, const std::string& what) {
  EXPECT_EQ(f.fields.size(), ours.size()) << what;
  for (const auto& [name, expected] : ours) {
    const auto it = f.fields.find(name);
    if (it == f.fields.end()) {
      ADD_FAILURE() << what << ": node-mavlink has no field " << name;
      continue;
    }
    EXPECT_EQ(parse_numbers(it->second), expected) << what << "." << name << " = " << it->second;
  }
}

// A 64-bit integer field compared exactly (doubles lose precision above 2^53).
void expect_u64(const NodeFrame& f, const std::string& name, std::uint64_t v) {
  EXPECT_EQ(f.fields.at(name), std::to_string(v)) << name;
}

}  // namespace

TEST(FlightLinkNpmCrossCheck, NodeMavlinkDecodesEveryFrameFlightLinkSends) {
  // GIVEN every message type flight-link can send, from the encoder and from the link core's own
  // output paths (HEARTBEAT, LANDING_TARGET, VISION_POSITION_ESTIMATE)
  fl::Encoder enc(1, 191);
  Bytes bytes;
  std::vector<std::pair<std::uint32_t, Values>> sent;
  std::vector<std::pair<std::string, std::uint64_t>> sent_u64;  // per frame: exact 64-bit field
  auto add = [&](const auto& m, const std::string& u64_name = "", std::uint64_t u64 = 0) {
    fl::encode(enc, m, bytes);
    sent.emplace_back(std::decay_t<decltype(m)>::kInfo.id, values(m));
    sent_u64.emplace_back(u64_name, u64);
  };
  fl::Heartbeat hb;
  hb.type = fl::kMavTypeOnboardController;
  hb.autopilot = fl::kMavAutopilotInvalid;
  hb.system_status = fl::kMavStateActive;
  hb.custom_mode = 0xDEADBEEF;
  add(hb);
  fl::HighresImu imu;
  imu.time_usec = 0x0123456789ABull;
  imu.xacc = 1.25f;
  imu.yacc = -0.001f;
  imu.zacc = -9.80665f;
  imu.xgyro = 1e-4f;
  imu.zmag = 0.3f;
  imu.temperature = 40.5f;
  imu.fields_updated = 0x003F;
  imu.id = 3;
  add(imu, "time_usec", imu.time_usec);
  fl::ScaledImu s;
  s.time_boot_ms = 4000000000u;
  s.xacc = -32768;
  s.zacc = 32767;
  s.zgyro = -1;
  s.temperature = -1234;
  add(s);
  fl::Attitude att;
  att.time_boot_ms = 77;
  att.roll = 0.5f;
  att.yaw = -3.14159f;
  att.yawspeed = 2.5e-3f;
  add(att);
  fl::LocalPositionNed lp;
  lp.time_boot_ms = 99;
  lp.x = 1e3f;
  lp.z = -0.015625f;
  lp.vy = 7.0f;
  add(lp);
  fl::LandingTarget lt;
  lt.time_usec = 1'700'000'000'123'456ull;
  lt.target_num = 4;
  lt.frame = fl::kMavFrameLocalNed;
  lt.distance = 3.5f;
  lt.x = -1.0f;
  lt.y = 2.5f;
  lt.z = 0.125f;
  lt.q = {1.0f, 0.0f, 0.0f, 0.0f};
  lt.type = fl::kLandingTargetTypeVisionOther;
  lt.position_valid = 1;
  add(lt, "time_usec", lt.time_usec);
  fl::LandingTarget lt_short;  // extensions zero: truncated to the base fields (and less)
  lt_short.time_usec = 5;
  lt_short.angle_x = 0.25f;
  add(lt_short);
  fl::VisionPositionEstimate v;
  v.usec = 123;
  v.x = 1.5f;
  v.yaw = 0.75f;
  for (std::size_t i = 0; i < v.covariance.size(); ++i) v.covariance[i] = 0.5f * float(i);
  v.reset_counter = 9;
  add(v);
  fl::Timesync ts;
  ts.tc1 = 1'000'000'000'000'000'000ll;
  ts.ts1 = 42;
  ts.target_system = 1;
  ts.target_component = 1;
  add(ts, "tc1", static_cast<std::uint64_t>(ts.tc1));

  // The link core's own output: a heartbeat, and a fix as LANDING_TARGET + vision position.
  fl::Params params;
  params.clock = fl::ClockMode::FcBoot;
  params.send_vision_position = true;
  fl::FlightLink link(params);
  {
    fl::Encoder fc(1, 1);
    Bytes in;
    fl::LocalPositionNed pos;
    pos.time_boot_ms = 2000;
    pos.x = 3;
    pos.y = 4;
    pos.z = -5;
    fl::encode(fc, pos, in);
    link.receive(in, 0, true, [](const fl::ImuReading&) {});
  }
  ASSERT_TRUE(link.heartbeat_due(0, bytes));
  fl::LocationFix fix;
  fix.stamp_ns = 2'000'000'000;
  fix.p_W = {0.5, 1.0, 5.0};  // W = ENU: 0.5 E, 1 N, 5 up
  fix.covariance_W = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  fix.usable = true;
  ASSERT_EQ(link.on_fix(fix, 0, bytes), 2);
  // Expected by hand: pad = vehicle (3 N, 4 E, -5 D) - (1 N, 0.5 E, -5 D) = (2, 3.5, 0).
  fl::LandingTarget lt_core;
  lt_core.time_usec = 2'000'000;
  lt_core.frame = 1;
  lt_core.distance = static_cast<float>(std::sqrt(0.25 + 1.0 + 25.0));
  lt_core.x = 2.0f;
  lt_core.y = 3.5f;
  lt_core.z = 0.0f;
  lt_core.q = {1, 0, 0, 0};
  lt_core.type = 3;
  lt_core.position_valid = 1;

  const auto file = temp_file("flight_link_out");
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  // WHEN node-mavlink reads the byte stream
  const NodeOutput out = run_node("decode", file);
  std::filesystem::remove(file);

  // THEN every frame is valid to it, and every field equals what was sent
  ASSERT_EQ(out.frames.size(), sent.size() + 3) << out.summary;
  EXPECT_EQ(out.summary,
            "summary valid=" + std::to_string(sent.size() + 3) + " invalid=0 unknown=0");
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const NodeFrame& f = out.frames[i];
    EXPECT_EQ(f.msgid, sent[i].first) << i;
    EXPECT_EQ(f.sysid, 1);
    EXPECT_EQ(f.compid, 191);
    EXPECT_EQ(f.seq, static_cast<int>(i));
    EXPECT_EQ(f.protocol, "MAV_V2");
    expect_same_fields(f, sent[i].second, "frame " + std::to_string(i));
    if (!sent_u64[i].first.empty()) expect_u64(f, sent_u64[i].first, sent_u64[i].second);
  }
  const NodeFrame& hb_core = out.frames[sent.size()];
  EXPECT_EQ(hb_core.msgid, 0u);
  EXPECT_EQ(hb_core.fields.at("type"), "18");      // MAV_TYPE_ONBOARD_CONTROLLER
  EXPECT_EQ(hb_core.fields.at("autopilot"), "8");  // MAV_AUTOPILOT_INVALID
  EXPECT_EQ(hb_core.compid, 191);
  const NodeFrame& lt_frame = out.frames[sent.size() + 1];
  ASSERT_EQ(lt_frame.msgid, 149u);
  expect_same_fields(lt_frame, values(lt_core), "core LANDING_TARGET");
  const NodeFrame& v_frame = out.frames[sent.size() + 2];
  ASSERT_EQ(v_frame.msgid, 102u);
  EXPECT_EQ(parse_numbers(v_frame.fields.at("x")), std::vector<double>{1.0});   // north
  EXPECT_EQ(parse_numbers(v_frame.fields.at("y")), std::vector<double>{0.5});   // east
  EXPECT_EQ(parse_numbers(v_frame.fields.at("z")), std::vector<double>{-5.0});  // down
  EXPECT_EQ(parse_numbers(v_frame.fields.at("covariance"))[0], double(0.02f));
}

TEST(FlightLinkNpmCrossCheck, FlightLinkDecodesEveryFrameNodeMavlinkEncodes) {
  // GIVEN frames node-mavlink encoded (MAVLink 2 with its truncation, and one MAVLink 1), with
  // the field values it reports
  const auto file = temp_file("flight_link_in");
  const NodeOutput expected = run_node("encode", file);
  std::ifstream in(file, std::ios::binary);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  ASSERT_GE(expected.frames.size(), 9u);

  // WHEN flight-link's parser reads them
  fl::Parser parser(fl::find_message);
  std::vector<fl::Frame> frames;
  parser.feed(bytes, [&](const fl::Frame& f) { frames.push_back(f); });
  parser.flush([&](const fl::Frame& f) { frames.push_back(f); });

  // THEN every frame is accepted and every field equals node-mavlink's value
  EXPECT_EQ(parser.counters().skipped_total(), 0u);
  EXPECT_EQ(parser.counters().bytes_skipped, 0u);
  ASSERT_EQ(frames.size(), expected.frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const fl::Frame& f = frames[i];
    const NodeFrame& e = expected.frames[i];
    const std::string what =
        "frame " + std::to_string(i) + " (msgid " + std::to_string(e.msgid) + ")";
    EXPECT_EQ(f.msgid, e.msgid) << what;
    EXPECT_EQ(f.sysid, e.sysid) << what;
    EXPECT_EQ(f.compid, e.compid) << what;
    EXPECT_EQ(f.seq, e.seq) << what;
    EXPECT_EQ(f.payload_len, e.payload_len) << what;
    EXPECT_EQ(f.version, e.protocol == "MAV_V1" ? 1 : 2) << what;
    switch (f.msgid) {
      case fl::Heartbeat::kInfo.id: {
        fl::Heartbeat m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::HighresImu::kInfo.id: {
        fl::HighresImu m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        expect_u64(e, "time_usec", m.time_usec);
        break;
      }
      case fl::ScaledImu::kInfo.id: {
        fl::ScaledImu m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::Attitude::kInfo.id: {
        fl::Attitude m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::LocalPositionNed::kInfo.id: {
        fl::LocalPositionNed m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::LandingTarget::kInfo.id: {
        fl::LandingTarget m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::VisionPositionEstimate::kInfo.id: {
        fl::VisionPositionEstimate m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        break;
      }
      case fl::Timesync::kInfo.id: {
        fl::Timesync m;
        fl::decode(f, m);
        expect_same_fields(e, values(m), what);
        expect_u64(e, "ts1", static_cast<std::uint64_t>(m.ts1));
        break;
      }
      default:
        ADD_FAILURE() << what << ": unexpected message";
    }
  }

  // AND the link core turns node-mavlink's HIGHRES_IMU into an IMU reading in frame D.
  fl::Params params;
  params.clock = fl::ClockMode::FcBoot;
  fl::FlightLink link(params);
  std::vector<fl::ImuReading> readings;
  link.receive(bytes, 0, true, [&](const fl::ImuReading& r) { readings.push_back(r); });
  ASSERT_EQ(readings.size(), 1u);  // HIGHRES_IMU; the SCALED_IMU after it is ignored (auto)
  EXPECT_EQ(readings[0].stamp_ns, 123456789012ll * 1000);
  EXPECT_DOUBLE_EQ(readings[0].accel_D.x(), 0.25);
  EXPECT_DOUBLE_EQ(readings[0].accel_D.y(), 0.125);             // FRD y -> FLU -y
  EXPECT_DOUBLE_EQ(readings[0].accel_D.z(), double(9.80665f));  // FRD z -> FLU -z
  EXPECT_EQ(link.counters().heartbeats_in, 2u);
  EXPECT_EQ(link.counters().imu_ignored, 1u);
}
