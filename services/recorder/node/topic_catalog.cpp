#include "topic_catalog.hpp"

#include <cstdio>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <sstream>

#include "mmeloc/dds/profiles.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/cdr_decode.hpp"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/msg/GroundTruthPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/msg/ObjectTrackPubSubTypes.h"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "mmeloc/msg/ServiceHealthPubSubTypes.h"

namespace mmeloc::recorder_node {

namespace {

namespace mdds = mmeloc::dds;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubType>
bool decode(const std::vector<std::uint8_t>& bytes, typename PubSubType::type& sample) {
  return msg::decode_cdr<PubSubType>(bytes, sample);
}

/// A type support with the name, size bound and key of `Real` that keeps samples serialised: the
/// payload is copied in and out as it is, never decoded (except to compute a key).
template <class Real>
class RawPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawSample;

  RawPubSubType() {
    setName(real_.getName());
    m_typeSize = real_.m_typeSize;
    m_isGetKeyDefined = real_.m_isGetKeyDefined;
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    payload->encapsulation = bytes[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(SerializedPayload_t* payload, void* data) override {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }

  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }

  bool getKey(void* data, InstanceHandle_t* handle, bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    typename Real::type sample;
    if (!decode<Real>(static_cast<RawSample*>(data)->bytes, sample)) return false;
    return real_.getKey(&sample, handle, force_md5);
  }

 private:
  Real real_;
};

template <class Real>
bool remap_pad(std::vector<std::uint8_t>& bytes, const std::string& pad) {
  typename Real::type sample;
  if (!decode<Real>(bytes, sample)) return false;
  sample.header().pad_id() = pad.c_str();
  Real type;
  SerializedPayload_t out(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &out)) return false;
  bytes.assign(out.data, out.data + out.length);
  return true;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

template <class Real>
TopicKind make_kind(std::string_view topic, std::string_view idl_stem,
                    std::string_view writer_profile, std::string_view reader_profile) {
  TopicKind k;
  k.topic = std::string(topic);
  k.type_name = Real().getName();
  k.idl = self_contained_idl(idl_stem);
  k.writer_profile = std::string(writer_profile);
  k.reader_profile = std::string(reader_profile);
  const std::string profile = k.reader_profile;
  const std::string wprofile = k.writer_profile;
  k.make_reader = [t = k.topic, profile](mdds::Participant& p, std::string_view partition,
                                         mdds::Reader<RawSample>::Callback cb) {
    return p.make_reader<RawPubSubType<Real>>(t, profile, partition, std::move(cb));
  };
  k.make_writer = [t = k.topic, wprofile](mdds::Participant& p, std::string_view partition) {
    return p.make_writer<RawPubSubType<Real>>(t, wprofile, partition);
  };
  k.remap_pad = remap_pad<Real>;
  k.pose = [](const std::vector<std::uint8_t>&) { return std::optional<recorder::PoseStamped>{}; };
  return k;
}

std::vector<TopicKind> build_catalog() {
  namespace topics = mdds::topics;
  namespace profiles = mdds::profiles;
  std::vector<TopicKind> c;
  c.push_back(make_kind<msg::EventPacketPubSubType>(topics::kEvents, "EventPacket",
                                                    profiles::kSensorStreamLarge,
                                                    profiles::kRecorderSensorReader));
  c.push_back(make_kind<msg::RadarScanPubSubType>(topics::kRadar, "RadarScan",
                                                  profiles::kSensorStream,
                                                  profiles::kRecorderSensorReader));
  c.push_back(make_kind<msg::ImuSamplePubSubType>(topics::kImu, "ImuSample",
                                                  profiles::kSensorStream,
                                                  profiles::kRecorderSensorReader));
  c.push_back(make_kind<msg::DroneMeasurementPubSubType>(
      topics::kDroneMeasurement, "DroneMeasurement", profiles::kEstimate, profiles::kRecorderReader));
  c.push_back(make_kind<msg::ObjectTrackArrayPubSubType>(
      topics::kObjectTracks, "ObjectTrack", profiles::kEstimate, profiles::kRecorderReader));

  TopicKind location = make_kind<msg::DroneLocationPubSubType>(
      topics::kDroneLocation, "DroneLocation", profiles::kEstimate, profiles::kRecorderReader);
  // DroneLocation carries no orientation: the TUM quaternion is the identity.
  location.pose = [](const std::vector<std::uint8_t>& bytes) -> std::optional<recorder::PoseStamped> {
    msg::DroneLocation m;
    if (!decode<msg::DroneLocationPubSubType>(bytes, m)) return std::nullopt;
    recorder::PoseStamped p;
    p.stamp_ns = m.header().stamp_ns();
    for (int i = 0; i < 3; ++i) p.p[i] = m.p_W()[i];
    return p;
  };
  location.trajectory_columns = {"stamp_ns", "pad_id", "seq", "track_id", "x_W", "y_W", "z_W",
                                 "vx_W", "vy_W", "vz_W", "status", "window_size"};
  location.trajectory_row = [](const std::vector<std::uint8_t>& bytes) {
    msg::DroneLocation m;
    if (!decode<msg::DroneLocationPubSubType>(bytes, m)) return std::vector<std::string>{};
    return std::vector<std::string>{
        std::to_string(m.header().stamp_ns()), m.header().pad_id().to_string(),
        std::to_string(m.header().seq()), std::to_string(m.track_id()), num(m.p_W()[0]),
        num(m.p_W()[1]), num(m.p_W()[2]), num(m.v_W()[0]), num(m.v_W()[1]), num(m.v_W()[2]),
        std::to_string(static_cast<int>(m.status())), std::to_string(m.window_size())};
  };
  c.push_back(std::move(location));

  TopicKind truth = make_kind<msg::GroundTruthPubSubType>(
      topics::kGroundTruth, "GroundTruth", profiles::kEstimate, profiles::kRecorderReader);
  truth.pose = [](const std::vector<std::uint8_t>& bytes) -> std::optional<recorder::PoseStamped> {
    msg::GroundTruth m;
    if (!decode<msg::GroundTruthPubSubType>(bytes, m)) return std::nullopt;
    recorder::PoseStamped p;
    p.stamp_ns = m.header().stamp_ns();
    for (int i = 0; i < 3; ++i) p.p[i] = m.p_W()[i];
    // q_WD is stored w, x, y, z; TUM wants x, y, z, w.
    p.q_xyzw[0] = m.q_WD()[1];
    p.q_xyzw[1] = m.q_WD()[2];
    p.q_xyzw[2] = m.q_WD()[3];
    p.q_xyzw[3] = m.q_WD()[0];
    return p;
  };
  truth.trajectory_columns = {"stamp_ns", "pad_id", "seq", "object_id", "x_W", "y_W", "z_W",
                              "vx_W", "vy_W", "vz_W", "qw", "qx", "qy", "qz"};
  truth.trajectory_row = [](const std::vector<std::uint8_t>& bytes) {
    msg::GroundTruth m;
    if (!decode<msg::GroundTruthPubSubType>(bytes, m)) return std::vector<std::string>{};
    return std::vector<std::string>{
        std::to_string(m.header().stamp_ns()), m.header().pad_id().to_string(),
        std::to_string(m.header().seq()), std::to_string(m.object_id()), num(m.p_W()[0]),
        num(m.p_W()[1]), num(m.p_W()[2]), num(m.v_W()[0]), num(m.v_W()[1]), num(m.v_W()[2]),
        num(m.q_WD()[0]), num(m.q_WD()[1]), num(m.q_WD()[2]), num(m.q_WD()[3])};
  };
  c.push_back(std::move(truth));

  // Health is keyed per instance: the `health` reader keeps one report per instance.
  c.push_back(make_kind<msg::ServiceHealthPubSubType>(topics::kHealth, "ServiceHealth",
                                                      profiles::kHealth, profiles::kHealth));
  return c;
}

std::string strip_includes(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, 8, "#include") == 0) continue;
    out += line;
    out += '\n';
  }
  return out;
}

}  // namespace

std::string self_contained_idl(std::string_view stem) {
  if (stem == "Header") return strip_includes(idl_file_text("Header"));
  return strip_includes(idl_file_text("Header")) + "\n" + strip_includes(idl_file_text(stem));
}

const std::vector<TopicKind>& catalog() {
  static const std::vector<TopicKind> c = build_catalog();
  return c;
}

const TopicKind* find_kind(std::string_view topic) {
  for (const auto& k : catalog())
    if (k.topic == topic) return &k;
  return nullptr;
}

}  // namespace mmeloc::recorder_node
